// libFuzzer: the node-set selectors ("lowest 5 along z", "nearest 1 to
// 100, 0, 0", index lists ...) on the 42 nodes of an icosphere.
#include <cello/base/exceptions.h>
#include <cello/geometry/node_sets.h>
#include <cello/geometry/surface_mesh.h>

#include <cstdint>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  static const cello::SurfaceMesh mesh = cello::make_icosphere (1, 5.0);
  const std::string selector (reinterpret_cast<const char *> (data), size);
  try
    {
      for (const unsigned int i : cello::select_nodes (mesh.vertices, selector))
        if (i >= mesh.vertices.size ())
          __builtin_trap (); // a selection outside the mesh is a bug
    }
  catch (const cello::InputError &)
    {}
  return 0;
}

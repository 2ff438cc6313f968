// libFuzzer: the surface mesh readers (OFF, OBJ, PLY, STL through CGAL) and
// the validation of what they read. The first byte picks the format.
#include <cello/base/exceptions.h>
#include <cello/geometry/mesh_io.h>

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  if (size == 0)
    return 0;
  static const char *const extensions[] = {".off", ".obj", ".ply", ".stl"};
  const std::string        name         = "/tmp/cello-fuzz-mesh-" +
                           std::to_string (getpid ()) + extensions[data[0] % 4];
  {
    std::ofstream out (name, std::ios::binary | std::ios::trunc);
    out.write (reinterpret_cast<const char *> (data + 1),
               std::streamsize (size - 1));
  }
  try
    {
      (void)cello::read_surface_mesh (name);
    }
  catch (const cello::InputError &)
    {}
  return 0;
}

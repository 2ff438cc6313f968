"""Reading cello's cell surfaces (.vtp VTK XML: zlib-compressed appended
binary, cello's default, or ASCII; a .pvtp of one .vtp piece per MPI rank
when the cells were distributed) and .pvd series."""
import os
import struct
import xml.etree.ElementTree as ET
import zlib

_TYPES = {"Float64": "d", "Float32": "f", "Int64": "q", "Int32": "i",
          "UInt64": "Q", "UInt32": "I", "UInt8": "B", "Int8": "b"}


def read_pvd(path):
    """[(time, absolute file)] of a .pvd collection."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [(float(d.get("timestep")), os.path.join(base, d.get("file")))
            for d in root.findall("./Collection/DataSet")]


class VtkXml:
    """The XML tree of a VTK XML file and the values of its DataArrays,
    inline (ascii) or in the appended section (raw, optionally zlib)."""

    def __init__(self, path):
        raw = open(path, "rb").read()
        at = raw.find(b"<AppendedData")
        if at < 0:
            self.root, self.blob = ET.fromstring(raw), None
        else:
            # The header is valid XML once closed; the data follow '_'.
            self.root = ET.fromstring(raw[:at] + b"</VTKFile>")
            self.blob = raw[raw.index(b"_", at) + 1:]
        self.compressed = self.root.get("compressor") == "vtkZLibDataCompressor"
        if self.blob is not None and self.root.get("header_type", "UInt32") != "UInt64":
            raise ValueError(f"{path}: appended data with header_type UInt64 only are read")

    def values(self, array):
        """The numbers of a DataArray element, flat."""
        kind = _TYPES[array.get("type")]
        if array.get("format") != "appended":
            text = array.text or ""
            return [float(v) for v in text.split()] if kind in "fd" else \
                [int(v) for v in text.split()]
        offset = int(array.get("offset"))
        blob = self.blob
        if not self.compressed:
            (size,) = struct.unpack_from("<Q", blob, offset)
            data = blob[offset + 8:offset + 8 + size]
        else:
            n, _, _ = struct.unpack_from("<QQQ", blob, offset)
            sizes = struct.unpack_from(f"<{n}Q", blob, offset + 24)
            at, parts = offset + 24 + 8 * n, []
            for s in sizes:
                parts.append(zlib.decompress(blob[at:at + s]))
                at += s
            data = b"".join(parts)
        count = len(data) // struct.calcsize(kind)
        return list(struct.unpack(f"<{count}{kind}", data))


def pieces(path):
    """The .vtp files of one frame: the file itself, or a .pvtp's pieces."""
    if not path.endswith(".pvtp"):
        return [path]
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [os.path.join(base, p.get("Source")) for p in root.findall("./PPolyData/Piece")]


def _read_piece(path):
    vtk = VtkXml(path)
    piece = vtk.root.find("./PolyData/Piece")
    values = vtk.values(piece.find("./Points/DataArray"))
    points = [tuple(values[i:i + 3]) for i in range(0, len(values), 3)]
    polys = piece.find("./Polys")
    connectivity = vtk.values(polys.find("./DataArray[@Name='connectivity']"))
    triangles = [tuple(connectivity[i:i + 3]) for i in range(0, len(connectivity), 3)]
    facet_data = {a.get("Name"): [float(v) for v in vtk.values(a)]
                  for a in piece.findall("./CellData/DataArray")}
    point_data = {}
    for a in piece.findall("./PointData/DataArray"):
        v = vtk.values(a)
        point_data[a.get("Name")] = [tuple(v[i:i + 3]) for i in range(0, len(v), 3)]
    return points, triangles, facet_data, point_data


def read_vtp(path, with_point_data=False):
    """Points [(x, y, z)], triangles [(a, b, c)] and facet data {name: [..]}
    of a .vtp, or of all pieces of a .pvtp joined (the node indices of each
    piece shifted past the ones before); with @p with_point_data also
    {name: [(x, y, z)]} per node (velocity, force)."""
    points, triangles, facet_data, point_data = [], [], {}, {}
    for piece in pieces(path):
        p, t, f, d = _read_piece(piece)
        shift = len(points)
        points += p
        triangles += [(a + shift, b + shift, c + shift) for a, b, c in t]
        for name, values in f.items():
            facet_data.setdefault(name, []).extend(values)
        for name, values in d.items():
            point_data.setdefault(name, []).extend(values)
    if with_point_data:
        return points, triangles, facet_data, point_data
    return points, triangles, facet_data


def read_cells(path):
    """One frame as {cell id: (nodes, triangles, facet values)}: per cell its
    nodes as (position, velocity, force) in the cell's order, its triangles
    in the cell's node numbering, and its facet data (type, aggregate,
    volume), so that frames whose cells were written in other pieces or
    another order compare cell by cell."""
    points, triangles, facets, nodes_data = read_vtp(path, with_point_data=True)
    ids = [int(i) for i in facets["cell_id"]]
    cells = {}
    for k, cell in enumerate(ids):
        cells.setdefault(cell, []).append(k)
    result = {}
    for cell, rows in cells.items():
        first = min(min(triangles[k]) for k in rows)
        last = max(max(triangles[k]) for k in rows)
        nodes = tuple((points[i], nodes_data["velocity"][i], nodes_data["force"][i])
                      for i in range(first, last + 1))
        local = tuple(tuple(v - first for v in triangles[k]) for k in rows)
        values = tuple((name, facets[name][rows[0]]) for name in sorted(facets)
                       if name != "cell_id")
        result[cell] = (nodes, local, values)
    return result


def frame_files(directory):
    """{frame number: file} of a run's cells frames (DIR/vtk/cells_NNNNN.vtp
    or .pvtp, not the pieces)."""
    frames = {}
    for name in os.listdir(os.path.join(directory, "vtk")):
        stem, extension = os.path.splitext(name)
        if name.startswith("cells_") and extension in (".vtp", ".pvtp") and \
                stem[6:].isdigit():
            frames[int(stem[6:])] = os.path.join(directory, "vtk", name)
    return frames


def type_names(path):
    """{type index: name} from a .vtp's field data ('type 0' = 'A', ...), or
    from a .pvtp's first piece."""
    root = VtkXml(pieces(path)[0]).root
    names = {}
    for array in root.findall("./PolyData/FieldData/Array"):
        label = array.get("Name", "")
        if label.startswith("type "):
            codes = [int(v) for v in (array.text or "").split()]
            names[int(label[5:])] = bytes(c for c in codes if c).decode()
    return names


def closest_output(series, time):
    """The (time, file) of a series closest to @p time."""
    return min(series, key=lambda item: abs(item[0] - time))

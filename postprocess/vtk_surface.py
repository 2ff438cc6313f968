"""Reading cello's cell surfaces (.vtp, ASCII VTK XML) and .pvd series."""
import os
import xml.etree.ElementTree as ET


def read_pvd(path):
    """[(time, absolute file)] of a .pvd collection."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [(float(d.get("timestep")), os.path.join(base, d.get("file")))
            for d in root.findall("./Collection/DataSet")]


def read_vtp(path):
    """Points [(x, y, z)], triangles [(a, b, c)] and facet data {name: [..]}."""
    piece = ET.parse(path).getroot().find("./PolyData/Piece")
    values = [float(v) for v in piece.find("./Points/DataArray").text.split()]
    points = [tuple(values[i:i + 3]) for i in range(0, len(values), 3)]
    polys = piece.find("./Polys")
    connectivity = [int(v) for v in polys.find("./DataArray[@Name='connectivity']").text.split()]
    triangles = [tuple(connectivity[i:i + 3]) for i in range(0, len(connectivity), 3)]
    facet_data = {a.get("Name"): [float(v) for v in a.text.split()]
                  for a in piece.findall("./CellData/DataArray")}
    return points, triangles, facet_data


def closest_output(series, time):
    """The (time, file) of a series closest to @p time."""
    return min(series, key=lambda item: abs(item[0] - time))

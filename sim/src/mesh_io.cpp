// Triangle meshes through VTK's readers (PLY, OBJ, STL); polygons and strips
// become triangles through vtkTriangleFilter.
#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "kestrel/declared_size.hpp"
#include "kestrel/sim/world_io.hpp"

#ifdef KESTREL_SIM_WITH_VTK
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#endif

namespace kestrel::sim {

MeshSpec load_mesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument("mesh file '" + path + "' does not exist");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".ply" && ext != ".obj" && ext != ".stl")
    throw std::invalid_argument("mesh file '" + path + "': unsupported format '" + ext + "' (use .ply, .obj or .stl)");
#ifdef KESTREL_SIM_WITH_VTK
  try {  // VTK allocates what a header claims: refused first if the file cannot hold it
    if (ext == ".ply") check_ply_size(path, "mesh file", true);
    if (ext == ".stl") check_stl_size(path, "mesh file");
    if (ext == ".obj") check_obj_indices(path, "mesh file");
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  vtkSmartPointer<vtkPolyDataAlgorithm> reader;
  if (ext == ".ply") {
    auto r = vtkSmartPointer<vtkPLYReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  } else if (ext == ".obj") {
    auto r = vtkSmartPointer<vtkOBJReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  } else {
    auto r = vtkSmartPointer<vtkSTLReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  // VTK's readers keep the vertex numbers a file gives its faces, and the
  // triangle filter then reads points that do not exist (found by fuzzing
  // PLY and OBJ): every cell is checked before it runs.
  reader->Update();
  vtkPolyData* raw = reader->GetOutput();
  const vtkIdType points = raw->GetNumberOfPoints();
  for (vtkCellArray* cells : {raw->GetVerts(), raw->GetLines(), raw->GetPolys(), raw->GetStrips()}) {
    if (!cells) continue;
    auto cell = vtk::TakeSmartPointer(cells->NewIterator());
    for (cell->GoToFirstCell(); !cell->IsDoneWithTraversal(); cell->GoToNextCell()) {
      vtkIdType n;
      const vtkIdType* ids;
      cell->GetCurrentCell(n, ids);
      for (vtkIdType k = 0; k < n; ++k)
        if (ids[k] < 0 || ids[k] >= points)
          throw std::invalid_argument("mesh file '" + path + "': a face names vertex " + std::to_string(ids[k]) +
                                      " of " + std::to_string(points));
    }
  }
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputConnection(reader->GetOutputPort());
  tri->Update();
  vtkPolyData* pd = tri->GetOutput();
  MeshSpec m;
  m.file = path;
  m.vertices.reserve(size_t(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double p[3];
    pd->GetPoint(i, p);
    m.vertices.emplace_back(p[0], p[1], p[2]);
  }
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    if (n != 3) continue;  // the triangle filter leaves only triangles among polygons
    m.triangles.emplace_back(int(ids[0]), int(ids[1]), int(ids[2]));
  }
  if (m.triangles.empty()) throw std::invalid_argument("mesh file '" + path + "' could not be read or holds no triangles");
  if (!std::all_of(m.vertices.begin(), m.vertices.end(), [](const Vec3& v) { return v.allFinite(); }))
    throw std::invalid_argument("mesh file '" + path + "' has non-finite vertices");
  return m;
#else
  throw std::invalid_argument("mesh file '" + path + "': libkestrel_sim was built without VTK, which reads meshes");
#endif
}

}  // namespace kestrel::sim

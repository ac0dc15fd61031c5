// 3MF (lib3mf, Debian's lib3mf-dev): the mesh in millimetres, one object, one build item —
// what slicers read with its size and units known (STL has neither).
#include <Model/COM/NMR_DLLInterfaces.h>

#include <fmt/format.h>

#include <string>
#include <vector>

#include "sketch/export.hpp"

namespace sketch {

namespace {

// lib3mf's objects, released in reverse order of their making.
class Handles {
 public:
  ~Handles() {
    for (auto it = held_.rbegin(); it != held_.rend(); ++it) NMR::lib3mf_release(*it);
  }
  template <class T>
  T* keep(T* p) {
    if (p) held_.push_back(p);
    return p;
  }

 private:
  std::vector<NMR::PLib3MFBase*> held_;
};

template <class Result>
void ok(Result r, const char* what) {
  if (r != LIB3MF_OK) throw MeshIOError(fmt::format("3MF: lib3mf could not {} (error {:#x})", what, static_cast<unsigned>(r)));
}

}  // namespace

std::string encode_3mf(const IndexedMesh& mesh, const ExportOptions& o) {
  using namespace NMR;
  Handles h;
  PLib3MFModel* model = nullptr;
  ok(lib3mf_createmodel(&model), "create a model");
  h.keep(model);
  ok(lib3mf_model_setunit(model, MODELUNIT_MILLIMETER), "set millimetres");
  PLib3MFModelMeshObject* object = nullptr;
  ok(lib3mf_model_addmeshobject(model, &object), "add the mesh");
  h.keep(object);
  ok(lib3mf_object_setnameutf8(object, "Sketchform model"), "name the mesh");
  // Millimetres: the mesh's units are metres_per_unit metres (a canvas pixel, or a mm).
  const double mm = o.metres_per_unit * 1000;
  std::vector<MODELMESHVERTEX> vertices(mesh.vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[i].m_fPosition[k] = static_cast<float>(mesh.vertices[i][k] * mm);
  std::vector<MODELMESHTRIANGLE> triangles(mesh.triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) triangles[t].m_nIndices[k] = mesh.triangles[t][std::size_t(k)];
  ok(lib3mf_meshobject_setgeometry(object, vertices.data(), DWORD(vertices.size()), triangles.data(), DWORD(triangles.size())),
     "set the geometry");
  PLib3MFModelBuildItem* item = nullptr;
  ok(lib3mf_model_addbuilditem(model, object, nullptr, &item), "add the build item");
  h.keep(item);
  PLib3MFModelWriter* writer = nullptr;
  ok(lib3mf_model_querywriter(model, "3mf", &writer), "make a writer");
  h.keep(writer);
  ULONG64 size = 0;
  ok(lib3mf_writer_getstreamsize(writer, &size), "measure the file");
  std::string bytes(size, '\0');
  ok(lib3mf_writer_writetobuffer(writer, reinterpret_cast<BYTE*>(bytes.data()), size), "write the file");
  return bytes;
}

}  // namespace sketch

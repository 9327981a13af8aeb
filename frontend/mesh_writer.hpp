// Writers of a TriangleMesh as Wavefront OBJ (text), binary STL, ascii PLY (a vertex and a face
// element) and COLLADA 1.4.1 (.dae), chosen by the file's extension and written atomically.
//
// They are written by hand, not through assimp's exporter, on purpose: the mesh worlds' tests
// read these files back through io/mesh_reader.hpp (assimp), so that a writer and a
// reader that are two independent implementations must agree on every cell of the world.
#pragma once

#include <string>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

struct MeshWriteOptions {
  // COLLADA only: metres per unit of the file (<unit meter>) and its <up_axis> (Z_UP or
  // Y_UP). The coordinates are converted so that a reader that honours both (as
  // read_mesh_file does) gets the same z-up world in metres back.
  double collada_meter = 1.0;
  std::string collada_up_axis = "Z_UP";
};

// "obj", "stl", "ply" or "dae" from the path's extension (any case); InputError(path, "",
// ...) for any other.
std::string mesh_format_of(const std::string& path);

// The file's bytes in `format` ("obj", "stl", "ply" or "dae"). InputError for an unknown
// format, a COLLADA unit that is not a finite number > 0 or an up axis other than Z_UP/Y_UP,
// and a face whose index is not a vertex's.
std::string mesh_file_bytes(const TriangleMesh& mesh, const std::string& format,
                            const MeshWriteOptions& options = {});

// Writes the mesh in the format of the path's extension, atomically (io/json_file.hpp's
// write_file_atomically: nothing is half-written on failure).
void write_mesh_file(const std::string& path, const TriangleMesh& mesh,
                     const MeshWriteOptions& options = {});

}  // namespace omnitraj

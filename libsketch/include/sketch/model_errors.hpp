// The modelling library's errors, one header for all of them (the input files' own,
// InputError, is proto's: sketch/errors.hpp). Each message is one line a user can act on.
#pragma once

#include <stdexcept>

namespace sketch {

// The drawing cannot be modelled with these parameters; the message says why.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A build stopped by its caller (a stop_token): nothing to report to the user.
class ModelCancelled : public ModelError {
 public:
  ModelCancelled() : ModelError("the build was cancelled") {}
};

// An image that cannot be read (sketch/image.hpp), naming the file.
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Shape from shading given an input or parameters it cannot use (sketch/shading/sfs.hpp).
class SfsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A mesh file that cannot be written or read, or a model that does not fit a size asked
// for (sketch/export.hpp, sketch/trimesh.hpp), naming the file.
class MeshIOError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sketch

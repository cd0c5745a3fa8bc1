// Small helpers over the HDF5 C API shared by results.h5 (study) and the training datasets
// (kinecal::dataset): owned handles, error checks, UTF-8 string attributes, and creation property
// lists with object time stamps off, so that the same content always gives the same bytes.
// An internal header of the target kinecal_base_h5 (base/CMakeLists.txt), which study and
// dataset link privately: HDF5's types never appear in a public header of kinecal.
#pragma once

#include <hdf5.h>

#include <functional>
#include <string>

namespace kinecal::base::h5 {

/// Owns an hid_t and closes it with the matching H5*close. Throws std::runtime_error
/// ("HDF5: <what> failed", with the operating system's reason when HDF5 gives one, e.g. ": No
/// space left on device") when constructed from a negative id.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what);
  ~Handle();
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Throws std::runtime_error ("HDF5: <what> failed[: reason]", as Handle) when status < 0.
void Check(herr_t status, const std::string& what);

/// A new variable-length UTF-8 string type (close with H5Tclose); negative on failure.
hid_t StringType();

/// A group (or dataset) creation property list with object time stamps off; negative on failure.
hid_t UntimedCreationList(hid_t list_class);

/// Creates group `name` under `parent`, without time stamps.
hid_t CreateGroup(hid_t parent, const std::string& name);

/// Creates the HDF5 file `path` atomically: `write` fills a new file of a unique name
/// PATH.tmp-XXXXXX (created exclusively: never through a symlink or into another writer's file),
/// which is then flushed, closed (each checked) and renamed to `path`, so a reader never sees a
/// half-written file. On any failure the temporary file is removed and OutputError ("PATH: what")
/// is thrown.
void WriteFileAtomic(const std::string& path, const std::function<void(hid_t file)>& write);

/// Writes a scalar UTF-8 string attribute.
void WriteAttribute(hid_t obj, const std::string& name, const std::string& value);

/// Reads a scalar string attribute; false if there is none (or it is not a string).
bool ReadAttribute(hid_t obj, const std::string& name, std::string* value);

}  // namespace kinecal::base::h5

#include "kinecal/study/h5.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "kinecal/atomic_file.h"

namespace kinecal::study::h5 {

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what)
    : id_(id), close_(close) {
  if (id_ < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

Handle::~Handle() { close_(id_); }

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

hid_t StringType() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

hid_t UntimedCreationList(hid_t list_class) {
  const hid_t list = H5Pcreate(list_class);
  if (list >= 0) H5Pset_obj_track_times(list, 0);
  return list;
}

hid_t CreateGroup(hid_t parent, const std::string& name) {
  Handle gcpl(UntimedCreationList(H5P_GROUP_CREATE), H5Pclose, "group creation list");
  return H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT);
}

namespace {

// Creates a new HDF5 file under a unique temporary name beside `path` (same file system, so the
// rename is atomic) and returns it with its name. The name is made by mkstemp and the file is
// created by HDF5 with H5F_ACC_EXCL (O_CREAT | O_EXCL), which never follows a symlink or opens a
// file someone else made: a name taken between the two is given up for another.
hid_t CreateUniqueTemporary(const std::string& path, std::string* tmp) {
  constexpr int kAttempts = 8;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    std::string pattern = path + kTemporarySuffix;
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) {
      throw std::runtime_error("cannot create a temporary file beside it: " +
                               std::string(std::strerror(errno)));
    }
    ::close(fd);
    *tmp = name.data();
    ::unlink(tmp->c_str());
    const hid_t file = H5Fcreate(tmp->c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
    if (file >= 0) return file;
  }
  throw std::runtime_error("HDF5: creating a temporary file beside it failed");
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::function<void(hid_t file)>& write) {
  std::string tmp;
  try {
    Handle file(CreateUniqueTemporary(path, &tmp), H5Fclose, "creating " + path + ".tmp-*");
    write(file.get());
  } catch (const std::runtime_error& e) {
    if (!tmp.empty()) std::remove(tmp.c_str());
    throw std::runtime_error(path + ": " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename " + tmp + ": " + reason);
  }
}

void WriteAttribute(hid_t obj, const std::string& name, const std::string& value) {
  Handle type(StringType(), H5Tclose, "string type");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle attr(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  const char* p = value.c_str();
  Check(H5Awrite(attr.get(), type.get(), &p), "writing attribute " + name);
}

bool ReadAttribute(hid_t obj, const std::string& name, std::string* value) {
  if (H5Aexists(obj, name.c_str()) <= 0) return false;
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "opening attribute " + name);
  Handle file_type(H5Aget_type(attr.get()), H5Tclose, "attribute type");
  if (H5Tget_class(file_type.get()) != H5T_STRING || H5Tis_variable_str(file_type.get()) <= 0) {
    return false;
  }
  Handle type(StringType(), H5Tclose, "string type");
  char* p = nullptr;
  Check(H5Aread(attr.get(), type.get(), &p), "reading attribute " + name);
  *value = p != nullptr ? p : "";
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, &p);
  return true;
}

}  // namespace kinecal::study::h5

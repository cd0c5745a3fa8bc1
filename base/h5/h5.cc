#include "h5.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "kinecal/atomic_file.h"

namespace kinecal::base::h5 {
namespace {

// The operating system's reason for the failure on HDF5's error stack ("...: No space left on
// device"), empty if the failure was not an I/O error; the file drivers put it in their
// descriptions as "error message = '...'".
herr_t FindSystemReason(unsigned /*n*/, const H5E_error2_t* e, void* data) {
  auto* reason = static_cast<std::string*>(data);
  static const std::string kKey = "error message = '";
  const std::string desc = e->desc != nullptr ? e->desc : "";
  const std::size_t at = desc.find(kKey);
  if (reason->empty() && at != std::string::npos) {
    const std::size_t begin = at + kKey.size();
    *reason = ": " + desc.substr(begin, desc.find('\'', begin) - begin);
  }
  return 0;
}

std::string Failed(const std::string& what) {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, FindSystemReason, &reason);
  return "HDF5: " + what + " failed" + reason;
}

// HDF5 cannot close a file whose write failed (e.g. a full disk): H5Fclose flushes again, fails
// again half way, frees the file's structure but not the names it holds, and leaves its id, which
// H5close, run at exit, closes a second time (a segfault, or "infinite loop closing library").
// So such a file is abandoned, not closed (below), and HDF5 is closed at exit by this process,
// not by itself, unless a file is abandoned or a close failed.
std::atomic<bool> g_failed_close{false};

void CloseLibraryAtExit() {
  if (!g_failed_close) H5close();
}

const bool kCloseRegistered = [] {
  H5dont_atexit();  // before the library's first use: this runs at static initialisation
  return std::atexit(CloseLibraryAtExit) == 0;
}();

// Abandons a file that could not be written (the caller removes it by name): it stays open and
// unused to the end of the process, its memory still HDF5's, and gives its disk blocks back at
// once, truncated to nothing through its descriptor.
void Abandon(hid_t file) {
  g_failed_close = true;
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle != nullptr) {
    [[maybe_unused]] const int ignored = ::ftruncate(*static_cast<int*>(handle), 0);
  }
}

}  // namespace

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what)
    : id_(id), close_(close) {
  if (id_ < 0) throw std::runtime_error(Failed(what));
}

Handle::~Handle() { close_(id_); }

void Check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(Failed(what));
}

hid_t StringType() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  if (t >= 0 && (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
    H5Tclose(t);
    return -1;  // as a failed H5Tcopy: the caller's Handle throws
  }
  return t;
}

hid_t UntimedCreationList(hid_t list_class) {
  const hid_t list = H5Pcreate(list_class);
  if (list >= 0 && H5Pset_obj_track_times(list, 0) < 0) {
    H5Pclose(list);
    return -1;
  }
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
  throw std::runtime_error(Failed("creating a temporary file beside it"));
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::function<void(hid_t file)>& write) {
  std::string tmp;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // this thread's errors: reported by exceptions
  try {
    const hid_t file = CreateUniqueTemporary(path, &tmp);
    try {
      write(file);  // its objects are closed (by their Handles) before the file
      Check(H5Fflush(file, H5F_SCOPE_LOCAL), "writing " + tmp);
    } catch (...) {
      Abandon(file);
      throw;
    }
    // The close writes what the flush left (the superblock's end of file): checked too.
    if (H5Fclose(file) < 0) {
      g_failed_close = true;
      throw std::runtime_error(Failed("closing " + tmp));
    }
  } catch (const std::runtime_error& e) {
    if (!tmp.empty()) std::remove(tmp.c_str());
    throw OutputError(path, e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError(path, "cannot rename " + tmp + " to it: " + reason);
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

}  // namespace kinecal::base::h5

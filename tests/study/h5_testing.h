// Reading results.h5 back in tests: every dataset of /trials as comparable text.
#pragma once

#include <hdf5.h>

#include <map>
#include <string>
#include <vector>

namespace kinecal::testing {

/// Each dataset of /trials in `path` as text (numbers by their bytes, strings as written), by
/// name; datasets named in `skip` are left out. Empty map if the file cannot be opened.
inline std::map<std::string, std::string> ReadTrialsH5(const std::string& path,
                                                       const std::vector<std::string>& skip) {
  std::map<std::string, std::string> out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t g = H5Gopen2(f, "trials", H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256];
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    bool skipped = false;
    for (const std::string& s : skip) skipped = skipped || s == name;
    if (skipped) continue;
    const hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(d);
    const hid_t space = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    std::string text;
    if (H5Tget_class(type) == H5T_STRING) {
      std::vector<char*> v(n);
      if (n > 0) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      for (char* s : v) text += std::string(s ? s : "") + "\n";
      if (n > 0) H5Dvlen_reclaim(type, space, H5P_DEFAULT, v.data());
    } else {
      std::vector<char> bytes(n * H5Tget_size(type));
      if (n > 0) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
      text.assign(bytes.begin(), bytes.end());
    }
    out[name] = text;
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(d);
  }
  H5Gclose(g);
  H5Fclose(f);
  return out;
}

}  // namespace kinecal::testing

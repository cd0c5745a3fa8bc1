#include "kinecal/study/results_h5.h"

#include <cstdlib>
#include <stdexcept>

#include "h5.h"
#include "kinecal/text.h"

namespace kinecal::study {
namespace {

namespace h5 = base::h5;
using h5::Check;
using h5::Handle;
using h5::StringType;
using h5::WriteAttribute;

class Writer {
 public:
  Writer(hid_t group, std::size_t n) : group_(group), n_(n) {
    dcpl_ = h5::UntimedCreationList(H5P_DATASET_CREATE);
    if (dcpl_ < 0) throw std::runtime_error("HDF5: dataset creation list failed");
  }
  ~Writer() { H5Pclose(dcpl_); }

  void Write(const std::string& name, hid_t file_type, hid_t mem_type, const void* data) {
    const hsize_t dims[1] = {static_cast<hsize_t>(n_)};
    Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "dataspace for " + name);
    Handle set(H5Dcreate2(group_, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl_,
                          H5P_DEFAULT),
               H5Dclose, "creating dataset " + name);
    if (n_ > 0) Check(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  }

  void Doubles(const std::string& name, const std::vector<double>& v) {
    Write(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data());
  }

  void Strings(const std::string& name, const std::vector<std::string>& v) {
    std::vector<const char*> ptrs;
    for (const std::string& s : v) ptrs.push_back(s.c_str());
    Handle type(StringType(), H5Tclose, "string type");
    Write(name, type.get(), type.get(), ptrs.data());
  }

 private:
  hid_t group_;
  std::size_t n_;
  hid_t dcpl_;
};

bool AllNumbers(const std::vector<std::string>& v, std::vector<double>* out) {
  out->clear();
  for (const std::string& s : v) {
    double x = 0.0;
    if (!ParseFiniteDouble(s, &x)) return false;
    out->push_back(x);
  }
  return true;
}

void WriteFile(hid_t file, const std::vector<TrialRow>& rows,
               const std::vector<std::string>& sweep_keys,
               const std::map<std::string, std::string>& attributes) {
  Handle group(h5::CreateGroup(file, "trials"), H5Gclose, "creating /trials");
  const std::size_t n = rows.size();
  Writer w(group.get(), n);
  std::vector<long long> point(n), trial(n);
  std::vector<unsigned long long> seed(n);
  std::vector<std::string> status(n), message(n);
  for (std::size_t i = 0; i < n; ++i) {
    point[i] = rows[i].point;
    trial[i] = rows[i].trial;
    seed[i] = rows[i].seed;
    status[i] = rows[i].status;
    message[i] = rows[i].message;
  }
  w.Write("point", H5T_STD_I64LE, H5T_NATIVE_LLONG, point.data());
  w.Write("trial", H5T_STD_I64LE, H5T_NATIVE_LLONG, trial.data());
  for (std::size_t k = 0; k < sweep_keys.size(); ++k) {
    std::vector<std::string> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = rows[i].sweep[k];
    std::vector<double> x;
    if (AllNumbers(v, &x) && n > 0) {
      w.Doubles(sweep_keys[k], x);
    } else {
      w.Strings(sweep_keys[k], v);
    }
  }
  w.Write("seed", H5T_STD_U64LE, H5T_NATIVE_ULLONG, seed.data());
  w.Strings("status", status);
  w.Strings("message", message);
  const std::vector<std::string>& names = NumberColumnNames();
  for (int c = 0; c < kNumberColumns; ++c) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = rows[i].numbers[c];
    w.Doubles(names[c], v);
  }
  std::vector<double> sim_wall(n), trial_wall(n);
  for (std::size_t i = 0; i < n; ++i) {
    sim_wall[i] = rows[i].sim_wall_s;
    trial_wall[i] = rows[i].trial_wall_s;
  }
  w.Doubles("sim_wall_s", sim_wall);
  w.Doubles("trial_wall_s", trial_wall);
  for (const auto& [name, value] : attributes) WriteAttribute(group.get(), name, value);
}

}  // namespace

void WriteResultsH5(const std::string& path, const std::vector<TrialRow>& rows,
                    const std::vector<std::string>& sweep_keys,
                    const std::map<std::string, std::string>& attributes) {
  for (const std::string& k : sweep_keys) {
    if (k.find('/') != std::string::npos) {
      throw std::runtime_error(path + ": swept key '" + k + "' cannot name an HDF5 dataset");
    }
  }
  h5::WriteFileAtomic(path, [&](hid_t file) { WriteFile(file, rows, sweep_keys, attributes); });
}

}  // namespace kinecal::study

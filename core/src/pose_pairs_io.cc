#include "kinecal/pose_pairs_io.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal/text.h"

namespace kinecal {

namespace {

// A unit quaternion as written with a few digits: a norm further from 1 is an error rather than
// a rounding to normalise away.
constexpr double kQuaternionNormTolerance = 1e-3;

const std::vector<std::string>& QuaternionColumns() {
  static const std::vector<std::string> kColumns = {
      "x1", "y1", "z1", "qx1", "qy1", "qz1", "qw1", "x2", "y2", "z2", "qx2", "qy2", "qz2", "qw2"};
  return kColumns;
}

const std::vector<std::string>& MatrixColumns() {
  static const std::vector<std::string> kColumns = [] {
    std::vector<std::string> c;
    for (const char* m : {"A", "B"}) {
      for (int r = 0; r < 4; ++r) {
        for (int k = 0; k < 4; ++k) c.push_back(std::string(m) + "_" + std::to_string(r) + std::to_string(k));
      }
    }
    return c;
  }();
  return kColumns;
}

// What the header row says: the form (quaternion or matrix columns), where each wanted column
// is, and how many fields a row has at least.
struct CsvLayout {
  bool matrix_form = false;
  std::vector<int> index;  // of each of names()'s columns in a row
  size_t header_size = 0;
  const std::vector<std::string>& names() const {
    return matrix_form ? MatrixColumns() : QuaternionColumns();
  }
};

CsvLayout ReadHeader(const std::vector<std::string>& fields, const std::string& source_name,
                     int lineno) {
  std::map<std::string, int> pos;
  for (size_t i = 0; i < fields.size(); ++i) {
    const auto [at, inserted] = pos.emplace(fields[i], static_cast<int>(i));
    if (!inserted) {
      throw InputError(source_name, lineno, fields[i],
                       "column named twice (columns " + std::to_string(at->second + 1) + " and " +
                           std::to_string(i + 1) + ")");
    }
  }
  CsvLayout layout;
  layout.matrix_form = pos.count("A_00") && !pos.count("x1");
  for (const std::string& name : layout.names()) {
    const auto it = pos.find(name);
    if (it == pos.end()) {
      throw InputError(source_name, lineno, name,
                       "missing column in the header row (need x1,y1,z1,qx1,qy1,qz1,qw1,"
                       "x2,y2,z2,qx2,qy2,qz2,qw2, or A_00..A_33,B_00..B_33)");
    }
    layout.index.push_back(it->second);
  }
  layout.header_size = fields.size();
  return layout;
}

// The numbers of one data row, in the order of layout.names().
std::vector<double> ReadRowNumbers(const std::vector<std::string>& fields, const CsvLayout& layout,
                                   const std::string& source_name, int lineno) {
  if (fields.size() < layout.header_size) {
    throw InputError(source_name, lineno, "",
                     "short row: " + std::to_string(fields.size()) + " fields, header has " +
                         std::to_string(layout.header_size));
  }
  const std::vector<std::string>& names = layout.names();
  std::vector<double> v(names.size());
  for (size_t k = 0; k < names.size(); ++k) {
    if (!ParseFiniteDouble(fields[layout.index[k]], &v[k])) {
      throw InputError(source_name, lineno, names[k],
                       "not a finite number: '" + fields[layout.index[k]] + "'");
    }
  }
  return v;
}

// A_00..A_33, B_00..B_33: two row-major 4x4 matrices.
PosePair MatrixPair(const std::vector<double>& v, const std::string& source_name, int lineno) {
  auto pose = [&](int o, const char* field) {
    const Eigen::Matrix4d M = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(&v[o]);
    try {
      return Pose::FromMatrix(M);
    } catch (const std::invalid_argument& e) {
      throw InputError(source_name, lineno, field, e.what());
    }
  };
  return {pose(0, "A"), pose(16, "B")};
}

// x, y, z, qx, qy, qz, qw of each pose (quaternion written (x, y, z, w)).
PosePair QuaternionPair(const std::vector<double>& v, const std::string& source_name, int lineno) {
  auto pose = [&](int o, const char* field) {
    const Eigen::Quaterniond q(v[o + 6], v[o + 3], v[o + 4], v[o + 5]);
    const double n = q.norm();
    if (std::abs(n - 1.0) > kQuaternionNormTolerance) {
      std::ostringstream msg;
      msg << "quaternion norm is " << n << ", not 1";
      throw InputError(source_name, lineno, field, msg.str());
    }
    return Pose::FromQuaternion(q.normalized(), Eigen::Vector3d(v[o], v[o + 1], v[o + 2]));
  };
  return {pose(0, "qx1..qw1"), pose(7, "qx2..qw2")};
}

}  // namespace

std::vector<PosePair> ParsePosePairsCsv(const std::string& text, const std::string& source_name) {
  std::istringstream in(std::string(WithoutUtf8Bom(text)));
  std::string line;
  int lineno = 0;
  std::optional<CsvLayout> layout;  // once the header row is read
  std::vector<PosePair> pairs;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (!layout) {
      layout = ReadHeader(fields, source_name, lineno);
      continue;
    }
    const std::vector<double> v = ReadRowNumbers(fields, *layout, source_name, lineno);
    pairs.push_back(layout->matrix_form ? MatrixPair(v, source_name, lineno)
                                        : QuaternionPair(v, source_name, lineno));
  }
  if (!layout) throw InputError(source_name, 0, "", "empty file: no header row");
  return pairs;
}

std::vector<PosePair> ReadPosePairsCsv(const std::string& path) {
  return ParsePosePairsCsv(ReadFile(path), path);
}

std::string FormatPosePairsCsv(const std::vector<PosePair>& pairs) {
  std::ostringstream out;
  out.precision(17);
  out << "x1,y1,z1,qx1,qy1,qz1,qw1,x2,y2,z2,qx2,qy2,qz2,qw2\n";
  for (const auto& p : pairs) {
    for (const Pose* T : {&p.T_M1_E1, &p.T_M2_E2}) {
      const Eigen::Quaterniond q = T->quaternion();
      const Eigen::Vector3d& t = T->translation();
      out << t.x() << ',' << t.y() << ',' << t.z() << ',' << q.x() << ',' << q.y() << ','
          << q.z() << ',' << q.w() << (T == &p.T_M1_E1 ? "," : "\n");
    }
  }
  return out.str();
}

}  // namespace kinecal

#!/usr/bin/env bash
# kinecal as other projects get it: installed, or as a subproject. Builds and runs the consumer
# project beside this script (consumer/: find_package(kinecal) or add_subdirectory, links
# kinecal::core and kinecal::sim when there is one, checks FK and a solve).
#
#   package_test.sh install BUILD_DIR WORK_DIR [cmake args]   cmake --install BUILD_DIR into
#                                                             WORK_DIR/prefix, then `prefix`
#   package_test.sh prefix PREFIX WORK_DIR [cmake args]       an installed kinecal (e.g. /usr from
#                                                             the .deb): headers, CLI, consumer
#   package_test.sh subproject SOURCE_DIR WORK_DIR [cmake args]  consumer add_subdirectory()s
#                                                             SOURCE_DIR (pass -DKINECAL_BUILD_SIM=OFF
#                                                             for core only)
#   package_test.sh headers PREFIX                            only the check of installed headers
#
# [cmake args] go to the consumer's configure (compiler, launcher, build type). CMAKE overrides
# the cmake executable. Exit 0 when everything holds, non-zero otherwise.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cmake="${CMAKE:-cmake}"

# The installed public headers include no header of kinecal's private dependencies (yaml-cpp,
# HDF5, MuJoCo, OpenGL/OSMesa, libpng, Ceres, urdfdom) nor an internal header of kinecal's.
check_headers() {
  local prefix="$1" inc="$1/include"
  if [[ ! -f "$inc/kinecal/se3.h" ]]; then
    echo "package_test: no kinecal headers in $inc" >&2
    return 1
  fi
  local leaks
  leaks="$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](yaml-cpp/|hdf5|H5[A-Za-z]*\.h|mujoco|GL/|png\.h|ceres/|urdf|mj_convert\.h|urdf_links\.h|h5\.h|kinecal/yaml/)' \
             "$inc/kinecal" || true)"
  if [[ -n "$leaks" ]]; then
    echo "package_test: public headers include private dependencies:" >&2
    echo "$leaks" >&2
    return 1
  fi
  echo "package_test: $(find "$inc/kinecal" -name '*.h' | wc -l) headers under $inc/kinecal, no private includes"
}

# Configures, builds and runs the consumer; $1 = its build folder, $2 = the share dir it reads,
# the rest = cmake arguments.
build_and_run_consumer() {
  local build="$1" share="$2"
  shift 2
  rm -rf "$build"
  "$cmake" -S "$here/consumer" -B "$build" "$@" >"$build.configure.log" 2>&1 ||
    { cat "$build.configure.log" >&2; echo "package_test: consumer configure failed" >&2; return 1; }
  grep -E 'kinecal .* from ' "$build.configure.log" || true
  "$cmake" --build "$build" --target kinecal_consumer -j2 >"$build.build.log" 2>&1 ||
    { tail -50 "$build.build.log" >&2; echo "package_test: consumer build failed" >&2; return 1; }
  "$build/kinecal_consumer" "$share"
}

# An installed prefix: headers, `kinecal --version`, the consumer found by find_package.
check_prefix() {
  local prefix="$1" work="$2"
  shift 2
  check_headers "$prefix"
  "$prefix/bin/kinecal" --version
  for f in share/kinecal/scenarios/paper_ur10_pair.yaml share/kinecal/models/ur10/ur10.urdf \
           share/doc/kinecal/README.md; do
    [[ -f "$prefix/$f" ]] || { echo "package_test: $prefix/$f not installed" >&2; return 1; }
  done
  build_and_run_consumer "$work/consumer" "$prefix/share/kinecal" \
    -DCMAKE_PREFIX_PATH="$prefix" "$@"
  check_python "$prefix"
}

# The installed Python package, when the build had it: imported by Debian's python3 from the
# prefix alone (PYTHONPATH=PREFIX/lib/python3/dist-packages, not the build tree), FK and a solve.
check_python() {
  local site="$1/lib/python3/dist-packages"
  [[ -d "$site/kinecal" ]] || { echo "package_test: no Python package installed"; return 0; }
  (cd / && PYTHONPATH="$site" /usr/bin/python3 - "$1/share/kinecal/models/ur10/ur10.urdf" "$site" <<'PY'
import sys
import numpy as np
import kinecal
assert kinecal.__file__.startswith(sys.argv[2]), kinecal.__file__  # not the build tree's
r = kinecal.RobotModel.from_urdf(sys.argv[1])
Q = np.random.default_rng(1).uniform(-1, 1, size=(10, 6))
A = r.fk_batch(Q)
X = np.eye(4); X[0, 3] = 1.4
Y = np.diag([1.0, -1.0, -1.0, 1.0])
s = kinecal.solve(A, np.linalg.inv(X) @ A @ Y)
assert s.ok and np.allclose(s.T_M1_M2, X, atol=1e-9), s
print("package_test: installed Python package", kinecal.__version__, "at", kinecal.__file__)
PY
  ) || { echo "package_test: the installed Python package failed" >&2; return 1; }
}

mode="${1:-}"
case "$mode" in
  install)
    build_dir="$2" work="$3"
    shift 3
    rm -rf "$work"
    mkdir -p "$work"
    "$cmake" --install "$build_dir" --prefix "$work/prefix" >"$work/install.log" 2>&1 ||
      { tail -30 "$work/install.log" >&2; echo "package_test: cmake --install failed" >&2; exit 1; }
    echo "package_test: installed $build_dir into $work/prefix"
    others="$(find "$work/prefix/include" -mindepth 1 -maxdepth 1 ! -name kinecal)"
    if [[ -n "$others" ]]; then
      echo "package_test: include/ has more than kinecal/: $others" >&2
      exit 1
    fi
    check_prefix "$work/prefix" "$work" "$@"
    ;;
  prefix)
    prefix="$2" work="$3"
    shift 3
    mkdir -p "$work"
    check_prefix "$prefix" "$work" "$@"
    ;;
  subproject)
    source_dir="$2" work="$3"
    shift 3
    mkdir -p "$work"
    build_and_run_consumer "$work/subproject" "$source_dir" -DKINECAL_SOURCE_DIR="$source_dir" "$@"
    ;;
  headers)
    check_headers "$2"
    ;;
  *)
    sed -n '2,16p' "$0" >&2
    exit 2
    ;;
esac

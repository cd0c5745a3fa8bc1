# base tests: one file per base/src and base/h5 file, label `unit`.
foreach(name seed overrides parallel)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::base)
endforeach()
# The HDF5 helpers (internal target kinecal_base_h5).
kinecal_test(h5_test h5_test.cc LIBS kinecal::base_h5)

# sim tests: one file per sim/src file, label `sim`.
set(SIM_TEST_LIBS kinecal::sim)
kinecal_test(random_test random_test.cc LIBS ${SIM_TEST_LIBS} LABELS sim)

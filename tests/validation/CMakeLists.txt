# Low-resolution validation cases against experiments and analytic solutions (label physics):
# the same code as `sphkit validate` (validation/), with tolerances from docs/validation/report.md.
sph_add_gtest(validation_tests physics validation_test.cpp probes_test.cpp)
target_link_libraries(validation_tests PRIVATE sph::validation)

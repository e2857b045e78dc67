# `kestrel compare`: its statistics, OMPL's benchmark log format, portable
# draws; and the log a real compare writes read by OMPL's own tool.
kestrel_add_gtest(framework_compare_stats_test SOURCES portable_random_test.cpp LIBS kestrel_offline)

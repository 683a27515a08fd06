# Child processes and domain-id leases: the experiment runner's and the tests'.
hexapod_library(hexapod_proc AREA proc SOURCES child_process.cpp)

# MCAP writer and reader (https://mcap.dev/spec), for hexapod_record and hexapod_replay.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
hexapod_library(hexapod_mcap AREA mcap SOURCES writer.cpp reader.cpp crc32.cpp PRIVATE PkgConfig::ZSTD)

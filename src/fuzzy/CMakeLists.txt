# Fuzzy gain scheduler (Sect. 3.3): fuzzylite parses the FLL at load time only; the evaluation
# runs on our own arrays. Depends on nothing else of the project.
hexapod_library(hexapod_fuzzy AREA fuzzy
  SOURCES fll_loader.cpp gain_scheduler.cpp
  PRIVATE PkgConfig::FUZZYLITE)

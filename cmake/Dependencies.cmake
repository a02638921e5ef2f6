# All dependencies are Debian packages (scripts/install-deps.sh); nothing is downloaded.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
# Double-precision Bullet (Debian's -float64 build); see sim/src/precision_guard.cpp for the
# link-time guard that catches a float/double header-library mismatch.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# FCL through its CMake target: fcl.pc forces -std=c++11.
find_package(fcl 0.7 REQUIRED)

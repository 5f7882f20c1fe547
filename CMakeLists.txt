cmake_minimum_required(VERSION 3.25)
project(MarkerLabel VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Auto-annotation and review of ArUco markers for YOLO training sets")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MARKERLABEL_BUILD_TESTS "Build the Qt Test suite" ON)
option(MARKERLABEL_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(MARKERLABEL_BUILD_TOOLS "Build the developer tools in tools/" ON)
option(MARKERLABEL_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MARKERLABEL_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Sql Concurrent Charts Svg Test)
# data.yaml files come from Ultralytics, Roboflow, CVAT...: read them with a real YAML parser.
find_package(yaml-cpp 0.7 REQUIRED)
# ROS bags: zstd and LZ4-frame chunks (MCAP, rosbag2, ROS 1), bzip2 (ROS 1), CRC-32 (MCAP).
find_package(PkgConfig REQUIRED)
pkg_check_modules(zstd REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(lz4 REQUIRED IMPORTED_TARGET liblz4)
# Frames from raw bag images are stored as PNG through libdeflate (3x OpenCV's PNG speed).
pkg_check_modules(deflate REQUIRED IMPORTED_TARGET libdeflate)
# Every frame's bytes are hashed as it is annotated (so an image changed later is caught at
# export): XXH3 hashes at memory speed.
pkg_check_modules(xxhash REQUIRED IMPORTED_TARGET libxxhash)
find_package(BZip2 REQUIRED)
find_package(ZLIB REQUIRED)
qt_standard_project_setup()

# Name every OpenCV module: ${OpenCV_LIBS} without COMPONENTS would pull in highgui, which Debian
# builds against Qt5, and Qt5 + Qt6 in one process crashes.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn)
if(OpenCV_VERSION VERSION_LESS 4.7)
    find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn aruco)
else()
    find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn objdetect)
endif()
if(OpenCV_LIBS MATCHES "highgui")
    message(FATAL_ERROR "opencv_highgui must not be linked (Qt5): ${OpenCV_LIBS}")
endif()
message(STATUS "OpenCV ${OpenCV_VERSION}: ${OpenCV_LIBS}")

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
endif()
# lld where it is installed: about 60 test and tool programs link against the same libraries,
# and lld links each in a fifth of ld.bfd's time.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" MARKERLABEL_HAVE_LLD)
if(MARKERLABEL_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
endif()
# Each of those programs carries the libraries' debug information: 3 GB in build/ uncompressed,
# under half of that compressed (a CI link once failed where a disk may have run full).
check_linker_flag(CXX "-Wl,--compress-debug-sections=zlib" MARKERLABEL_HAVE_COMPRESSED_DEBUG)
if(MARKERLABEL_HAVE_COMPRESSED_DEBUG)
    add_link_options(-Wl,--compress-debug-sections=zlib)
endif()

if(MARKERLABEL_SANITIZE)
    # Any report fails the run: UB does not recover, ASan stops at the first error.
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()
if(MARKERLABEL_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "MARKERLABEL_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link) # coverage for libFuzzer in all code it reaches
endif()

add_subdirectory(third_party)
add_subdirectory(src)
add_subdirectory(app)

if(MARKERLABEL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(MARKERLABEL_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
if(MARKERLABEL_FUZZ)
    add_subdirectory(fuzz)
endif()
if(MARKERLABEL_BUILD_TOOLS)
    add_subdirectory(tools)
endif()
add_subdirectory(packaging)

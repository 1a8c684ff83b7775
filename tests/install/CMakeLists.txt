# A project outside mgdriver that uses the installed library through find_package (CI job).
cmake_minimum_required(VERSION 3.22)
project(mgdriver_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mgdriver 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mgdriver::mgd)

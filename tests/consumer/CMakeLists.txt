# A tiny downstream project: builds against an INSTALLED lpv through
# find_package(lpv) and links lpv::lpv. Used by the install_consumer test.
cmake_minimum_required(VERSION 3.16)
project(lpv_consumer LANGUAGES CXX)
find_package(lpv REQUIRED)
add_executable(lpv_consumer consumer.cc)
target_link_libraries(lpv_consumer PRIVATE lpv::lpv)

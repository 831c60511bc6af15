# A tiny project that uses an installed vsgrasp through find_package (run by the
# `install_consumer` test).
cmake_minimum_required(VERSION 3.25)
project(vsgrasp_consumer LANGUAGES CXX)
find_package(vsgrasp 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE vsgrasp::datasets vsgrasp::model)

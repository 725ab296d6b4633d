cmake_minimum_required(VERSION 3.20)
project(gwot_example_sinkhorn_point_clouds LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../gwot_example.cmake)
gwot_example(sinkhorn_point_clouds)

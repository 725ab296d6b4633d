cmake_minimum_required(VERSION 3.20)
project(gwot_example_graph_matching LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../gwot_example.cmake)
gwot_example(graph_matching)

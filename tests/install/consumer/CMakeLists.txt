# A program outside the hmco tree that builds against an installed hmco: find_package(hmco) and the
# imported targets only (configured by tests/install/check_consumer.cmake with CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.25)
project(hmco_consumer LANGUAGES CXX)  # C++ only: find_package(hmco) must not need C
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hmco 0.1 REQUIRED)
add_executable(hmco_consumer consumer.cpp)
target_link_libraries(hmco_consumer PRIVATE hmco::engine hmco::results)
target_compile_definitions(hmco_consumer PRIVATE HMCO_CONSUMER_VERSION="${hmco_VERSION}")

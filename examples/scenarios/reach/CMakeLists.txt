# The reach scenario as a plugin, built against an installed hmco:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<hmco prefix> && cmake --build build
#   hmco --plugin build/libhmco_reach.so run reach.toml
cmake_minimum_required(VERSION 3.25)
project(hmco_reach LANGUAGES CXX)

find_package(hmco REQUIRED)

# A plugin links hmco::plugin only (the headers, hmco's version and compile flags), never
# hmco::engine: it runs on the engine of the hmco that loads it.
add_library(hmco_reach MODULE reach.cpp reach_registration.cpp)
target_link_libraries(hmco_reach PRIVATE hmco::plugin)

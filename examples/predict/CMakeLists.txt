# An example program built against the installed foresight package, out of the source tree:
#   cmake --install build --prefix P
#   cmake -S examples/predict -B /tmp/example -DCMAKE_PREFIX_PATH=P && cmake --build /tmp/example
cmake_minimum_required(VERSION 3.22)
project(foresight_predict_example LANGUAGES CXX)
find_package(foresight 0.1 REQUIRED)
add_executable(predict_example main.cpp)
target_link_libraries(predict_example PRIVATE foresight::foresight)

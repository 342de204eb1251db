# All public headers compile when the nested `detail` namespaces of the
# library already exist: an unqualified `detail::` inside graindem::io,
# ::analyze, ::wave, ::validation or ::theory must mean what its author meant
# whatever the include order. (One translation unit: a compile per header
# would cost minutes of CI time.)
set(flags -std=c++20 -fsyntax-only)
foreach(dir ${INCLUDES})
  list(APPEND flags -I${dir})
endforeach()
file(GLOB_RECURSE headers RELATIVE ${SOURCE_DIR}/include ${SOURCE_DIR}/include/graindem/*.hpp)
list(SORT headers)
if(NOT WITH_MPI)
  # needs mpi.h
  list(FILTER headers EXCLUDE REGEX "decompose/mpi_")
endif()
set(all "namespace graindem::io::detail {}\nnamespace graindem::analyze::detail {}\nnamespace graindem::wave::detail {}\n")
string(APPEND all "namespace graindem::validation::detail {}\nnamespace graindem::theory::detail {}\n")
foreach(h ${headers})
  string(APPEND all "#include <${h}>\n")
endforeach()
file(WRITE ${WORK_DIR}/all.cpp "${all}int main() {}\n")
execute_process(COMMAND ${CXX} ${flags} ${WORK_DIR}/all.cpp RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the headers do not compile after the nested detail namespaces are declared:\n${err}")
endif()
list(LENGTH headers n)
message(STATUS "${n} headers checked")

# Tests (CTest). Minimal on the clearance branch; the lead's version supersedes it.
foreach(module clearance)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

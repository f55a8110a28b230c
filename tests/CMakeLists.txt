if(GNEP_BUILD_LCM)
  add_subdirectory(lcm)
endif()

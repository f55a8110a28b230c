# Apps; the LCM daemon lives in its own folder and needs liblcm-dev.
if(GNEP_BUILD_LCM)
  add_subdirectory(lcmd)
endif()

# The quickstart flies the catalogue's glider kinds (docs/concepts.md#the-catalogue):
# it links the study's library, or compiles its sources when apps/ is off.
soaring_add_example(quickstart SOURCES main.cpp)
if(SOARING_BUILD_APPS)
  target_link_libraries(quickstart PRIVATE soaring_study)
else()
  include("${PROJECT_SOURCE_DIR}/apps/study/sources.cmake")
  target_sources(quickstart PRIVATE ${SOARING_STUDY_SOURCES})
  target_include_directories(quickstart PRIVATE "${SOARING_STUDY_INCLUDE_DIR}")
endif()

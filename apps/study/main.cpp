// study (and study_mpi): the study's sweep driver. Everything is in
// soaring::study::cli (soaring/study/cli.hpp, src/cli.cpp); `study --help`
// lists the keys.

#include <soaring/study/cli.hpp>

int main(int argc, char** argv) { return soaring::study::cli(argc, argv); }

// The host of the test binaries' shared precompiled header (tests/CMakeLists.txt): an executable
// compiled with the tests' flags, so that the header it precompiles is valid for every test binary.
int main() { return 0; }

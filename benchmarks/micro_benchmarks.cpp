// micro_benchmarks: placeholder, being written.
int main() { return 0; }

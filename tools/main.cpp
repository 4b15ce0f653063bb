// rockcut: command-line entry point (subcommands are wired in later files).
int main() { return 0; }

// The `wisp` command (being assembled: see core/src/cli.cpp once it lands).
int main() { return 0; }

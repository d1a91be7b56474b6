# Sourced by main.sh and test.sh: installs what a fresh machine lacks, idempotently.
# Every step checks first, so a second run costs seconds.

setup_rust() {
    command -v cargo >/dev/null || { echo "cargo is required (rustup)" >&2; return 1; }
}

# Sourced by main.sh and test.sh: installs what a fresh machine lacks, idempotently.
# Each step checks first, so a second run costs seconds.

WASM_BINDGEN_VERSION=0.2.130 # must equal the `=` pin of wasm-bindgen in wasm/Cargo.toml
ROOT_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT_DIR/tests/.venv"
# Gymnasium 1.x, Stable-Baselines3 and torch (CPU), for the vector environment's tests and the
# deep-RL experiment; apart from $VENV, whose fmugym needs Gymnasium 0.29.
RL_VENV="$ROOT_DIR/tests/.venv-rl"

apt_install() {
    local missing=()
    for p in "$@"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
    if [ ${#missing[@]} -gt 0 ]; then
        echo "setup: apt-get install ${missing[*]}"
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
    fi
}

setup_rust() {
    command -v cargo >/dev/null || { echo "setup: cargo is required (rustup)" >&2; return 1; }
    # fmi-sys runs bindgen, which needs libclang.
    apt_install libclang-dev
}

setup_wasm() {
    rustup target list --installed | grep -q '^wasm32-unknown-unknown$' || rustup target add wasm32-unknown-unknown
    if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
        echo "setup: cargo install wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 5 minutes)"
        cargo install -q wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
    fi
    # binaryen's wasm-opt from npm (pinned in scripts/web-tools/package.json).
    if [ ! -x "$ROOT_DIR/scripts/web-tools/node_modules/.bin/wasm-opt" ]; then
        command -v npm >/dev/null || { echo "setup: npm is required (Node.js) for wasm-opt" >&2; return 1; }
        echo "setup: npm install binaryen (wasm-opt)"
        (cd "$ROOT_DIR/scripts/web-tools" && npm install --no-audit --no-fund --silent)
    fi
}

# The FMU's win64 binary: Rust's x86_64-pc-windows-gnu target, linked by Debian's MinGW-w64
# (.cargo/config.toml). fmi-sys's bindgen parses the FMI headers for that target with
# libclang, which then needs clang's own headers (mm_malloc.h) on its include path.
setup_win64() {
    rustup target list --installed | grep -q '^x86_64-pc-windows-gnu$' || rustup target add x86_64-pc-windows-gnu
    apt_install gcc-mingw-w64-x86-64
    local clang_include
    clang_include=$(ls -d /usr/lib/llvm-*/lib/clang/*/include | sort -V | tail -1)
    export BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-isystem $clang_include"
}

# Wine runs the win64 binary's test (tests/fmu/test_win64.py).
setup_wine() {
    apt_install wine wine64
}

# The project's venv, where scripts/build.sh installs the Python package.
setup_venv() {
    if [ ! -x "$VENV/bin/python" ]; then
        python3 -m venv "$VENV"
    fi
}

# The venv's test tools (tests/requirements.txt).
setup_python() {
    setup_venv
    if ! "$VENV/bin/python" -c "import fmpy, fmugym, pytest, fmu_manipulation_toolbox, gymnasium, ray" 2>/dev/null; then
        echo "setup: pip install fmpy fmu-manipulation-toolbox fmugym pytest gymnasium ray"
        "$VENV/bin/pip" install -q -r "$ROOT_DIR/tests/requirements.txt"
    fi
}

# The RL venv (tests/requirements-rl.txt) with the package installed (about 5 GB: torch).
setup_rl() {
    if [ ! -x "$RL_VENV/bin/python" ]; then
        python3 -m venv "$RL_VENV"
    fi
    if ! "$RL_VENV/bin/python" -c "import gymnasium, stable_baselines3, pytest; assert gymnasium.__version__ >= '1'" 2>/dev/null; then
        echo "setup: pip install gymnasium 1.x stable-baselines3 (torch) pytest into tests/.venv-rl"
        "$RL_VENV/bin/pip" install -q -r "$ROOT_DIR/tests/requirements-rl.txt"
    fi
    "$RL_VENV/bin/pip" install -q "$ROOT_DIR/python"
}

setup_browser() {
    # Firefox ESR is driven over WebDriver BiDi (playwright-core's moz-firefox channel).
    apt_install chromium chromium-driver firefox-esr
    # playwright-core as pinned in tests/web/package.json (1.62.1: later ones send BiDi
    # commands that Firefox ESR 153 does not know).
    local web="$ROOT_DIR/tests/web" pinned installed
    pinned=$(node -p "require('$web/package.json').dependencies['playwright-core']")
    installed=$(node -p "require('$web/node_modules/playwright-core/package.json').version" 2>/dev/null || true)
    if [ "$installed" != "$pinned" ]; then
        echo "setup: npm install playwright-core $pinned"
        (cd "$web" && npm install --no-audit --no-fund --silent)
    fi
}

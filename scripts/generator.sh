# Sourced by the build scripts: prints "-G Ninja" for a folder not configured yet when
# Ninja is installed, nothing otherwise (CMake refuses to switch an existing folder's
# generator).
cmake_generator() {
    if [[ ! -f "$1/CMakeCache.txt" ]] && command -v ninja >/dev/null; then
        echo "-G Ninja"
    fi
}

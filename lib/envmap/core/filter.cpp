#include <envmap/core/detail/name_table.h>
#include <envmap/core/filter.h>

#include <cmath>

namespace envmap {

namespace {
constexpr Named<Filter> kFilters[] = {
    {Filter::Area, "area", {"box"}},    {Filter::Exact, "exact", {"conservative"}},
    {Filter::Fast, "fast", {"mipmap"}}, {Filter::Gaussian, "gaussian"},
    {Filter::Bilinear, "bilinear"},     {Filter::Nearest, "nearest", {"point"}}};
}  // namespace

const char* filterName(Filter f) {
    return nameIn(kFilters, f);
}
std::optional<Filter> parseFilter(const std::string& name) {
    return parseIn(kFilters, name);
}
std::vector<std::string> filterNames() {
    return namesIn(kFilters);
}

std::vector<FilterTap> filterTaps(Filter f, int n, int m) {
    std::vector<FilterTap> taps;
    if (f == Filter::Gaussian) {
        // Support [-1, 1]^2 texels, twice the samples per axis to keep the spacing.
        const int gn = 2 * n, gm = 2 * m;
        const double sigma = 0.5;
        for (int b = 0; b < gm; ++b)
            for (int a = 0; a < gn; ++a) {
                const double dx = 2.0 * (a + 0.5) / gn - 1.0, dy = 2.0 * (b + 0.5) / gm - 1.0;
                taps.push_back({dx, dy, std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma))});
            }
        return taps;
    }
    for (int b = 0; b < m; ++b)
        for (int a = 0; a < n; ++a) taps.push_back({(a + 0.5) / n - 0.5, (b + 0.5) / m - 0.5, 1.0});
    return taps;
}

}  // namespace envmap

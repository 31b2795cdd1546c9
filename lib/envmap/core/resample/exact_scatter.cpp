#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/core/resample/exact_scatter.h>
#include <envmap/core/resample/texel_grid.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace envmap::resampling {
namespace {

// Most sub-texel levels below a source texel (64x64 sub-texels).
constexpr int kMaxDepth = 6;

class ExactArea {
  public:
    // A share of one source texel: output texel index and weight (a fraction of Omega_s).
    struct Piece {
        size_t cell;
        double weight;
    };

    ExactArea(const Image& src, const Layout& from, const Layout& to, int threads,
              const std::vector<double>& maxAbs)
        : src_(src),
          from_(from),
          to_(to),
          grid_(to, false),
          nc_(src.channels),
          ow_(to.width()),
          oh_(to.height()) {
        // The output's solid angle per pixel^2 at each texel centre and its slope across
        // the texel (differences a quarter texel either side), the pieces' density; NaN
        // marks texels partly outside the valid region, evaluated exactly per piece.
        const size_t n = static_cast<size_t>(ow_) * oh_;
        rho_.assign(n, 0.0f), gx_.assign(n, 0.0f), gy_.assign(n, 0.0f);
        chartOf_.resize(n);
        std::vector<double> rowMax(oh_, 0.0);
        parallelFor(oh_, threads, [&](int j) {
            std::vector<double> om(ow_);
            to_.rowSolidAngles(j, om.data());
            rowMax[j] = *std::max_element(om.begin(), om.end());
            for (int i = 0; i < ow_; ++i) {
                const size_t k = static_cast<size_t>(j) * ow_ + i;
                chartOf_[k] = -1;
                if (!(om[i] > 0)) continue;
                chartOf_[k] = static_cast<signed char>(to_.chart({i + 0.5, j + 0.5}));
                if (to_.texelPartial(i, j)) {
                    rho_[k] = std::numeric_limits<float>::quiet_NaN();
                    continue;
                }
                const Vec2 c{i + 0.5, j + 0.5};
                rho_[k] = static_cast<float>(to_.areaElement(c));
                gx_[k] = static_cast<float>(
                    2 * (to_.areaElement({c.x + 0.25, c.y}) - to_.areaElement({c.x - 0.25, c.y})));
                gy_[k] = static_cast<float>(
                    2 * (to_.areaElement({c.x, c.y + 0.25}) - to_.areaElement({c.x, c.y - 0.25})));
            }
        });
        const double maxOmega = *std::max_element(rowMax.begin(), rowMax.end());
        // 2^60 for the largest possible sum: 8x headroom below int64's range for the shares
        // the last sub-texel level moves between neighbours.
        scale_.resize(nc_);
        for (int c = 0; c < nc_; ++c)
            scale_[c] =
                maxAbs[c] > 0 && maxOmega > 0 ? std::ldexp(1.0, 60) / (maxAbs[c] * maxOmega) : 0.0;
        const LayoutKind fk = from_.spec().kind;
        multiChart_ = fk == LayoutKind::Cube || fk == LayoutKind::Paraboloid;
        maybePartial_ = from_.spec().edgeSampled() || fk == LayoutKind::Angular ||
                        fk == LayoutKind::MirrorBall || fk == LayoutKind::Paraboloid;
        setUpSeparableSource();
    }

    size_t cells() const { return static_cast<size_t>(ow_) * oh_; }

    // Source rows [j0, j1): add(cell, value x solid angle) for each share of each texel.
    // With symmetries (setSymmetries), only the first texel of each orbit is mapped and
    // split; its shares go, through each symmetry, from its image texel to the image cells.
    template <typename Add>
    void rows(int j0, int j1, const Add& add) const {
        const int w = from_.width();
        const size_t ng = syms_.size();
        std::vector<double> om(w), share(nc_), run(ng * nc_), scale(ng);
        std::vector<long long> runCell(ng);
        std::vector<const float*> vals(ng);
        std::vector<int> charts(w, 0), prevCharts;
        std::vector<char> mine(w, 1), prevMine;
        std::vector<Vertex> top(w + 1), bottom(w + 1);
        std::vector<Piece> pieces;
        bool haveBottom = false;
        // The cell's images under the symmetries, kept for the last cell asked (runs of
        // texels ask for the same one).
        std::vector<size_t> images(ng);
        long long imagesOf = -1;
        auto imagesOfCell = [&](size_t cell) -> const std::vector<size_t>& {
            if (static_cast<long long>(cell) == imagesOf) return images;
            const int ci = static_cast<int>(cell % ow_), cj = static_cast<int>(cell / ow_);
            images[0] = cell;
            for (size_t g = 1; g < ng; ++g) {
                int oi, oj;
                syms_[g].out[chartOf_[cell]].apply(ci, cj, &oi, &oj);
                images[g] = static_cast<size_t>(oj) * ow_ + oi;
            }
            imagesOf = static_cast<long long>(cell);
            return images;
        };
        // A share `factor` (a fraction of the texel's solid angle) of the current texel,
        // and of each of its images, to the cell and its images.
        auto put = [&](size_t cell, double factor) {
            const std::vector<size_t>& img = imagesOfCell(cell);
            for (size_t g = 0; g < ng; ++g) {
                for (int k = 0; k < nc_; ++k) share[k] = double(vals[g][k]) * factor * scale[g];
                add(img[g], share.data());
            }
        };
        for (int j = j0; j < j1; ++j) {
            if (!rowColumns(j, &mine)) {
                haveBottom = false;
                continue;
            }
            from_.rowSolidAngles(j, om.data());
            if (multiChart_)
                for (int i = 0; i < w; ++i) charts[i] = from_.chart({i + 0.5, j + 0.5});
            if (haveBottom && (!multiChart_ || charts == prevCharts) && mine == prevMine)
                std::swap(top, bottom);
            else
                vertexLine(j, charts, mine, top.data());
            vertexLine(j + 1, charts, mine, bottom.data());
            haveBottom = true, prevMine = mine;
            if (multiChart_) prevCharts = charts;
            // Consecutive texels wholly inside one output texel are summed first (in
            // double, in texel order; per symmetry, their images) and added once.
            std::fill(runCell.begin(), runCell.end(), -1);
            auto flush = [&] {
                for (size_t g = 0; g < ng; ++g)
                    if (runCell[g] >= 0) add(static_cast<size_t>(runCell[g]), &run[g * nc_]);
                std::fill(runCell.begin(), runCell.end(), -1);
            };
            for (int i = 0; i < w; ++i) {
                if (!(om[i] > 0) || !mine[i]) continue;
                const bool partial = maybePartial_ && from_.texelPartial(i, j);
                for (size_t g = 0; g < ng; ++g) {
                    int si = i, sj = j;
                    if (g > 0) syms_[g].src[0].apply(i, j, &si, &sj);
                    vals[g] = src_.at(si, sj);
                    // (a rim texel's image has its own solid angle, equal up to rounding)
                    scale[g] = partial && g > 0 ? from_.texelSolidAngle(si, sj) / om[i] : 1.0;
                }
                const bool chartEdge = i + 1 < w && charts[i + 1] != charts[i];
                const long long cell = top[i].cell;
                if (!partial && !chartEdge && cell >= 0 && cell == top[i + 1].cell &&
                    cell == bottom[i + 1].cell && cell == bottom[i].cell) {
                    const std::vector<size_t>& img = imagesOfCell(static_cast<size_t>(cell));
                    for (size_t g = 0; g < ng; ++g) {
                        const long long c = static_cast<long long>(img[g]);
                        double* r = &run[g * nc_];
                        if (c != runCell[g]) {
                            if (runCell[g] >= 0) add(static_cast<size_t>(runCell[g]), r);
                            runCell[g] = c;
                            std::fill(r, r + nc_, 0.0);
                        }
                        for (int k = 0; k < nc_; ++k) r[k] += double(vals[g][k]) * om[i];
                    }
                    continue;
                }
                Vertex centre;
                if (separable_)
                    centre = vertexAt(rowMid_[j].x * eastMid_[i] + rowMid_[j].y * north_);
                if (!partial && !chartEdge &&
                    splitByOneLine(top[i], top[i + 1], bottom[i + 1], bottom[i],
                                   separable_ ? &centre : nullptr, om[i], put))
                    continue;
                // Corners in order (i, j), (i+1, j), (i+1, j+1), (i, j+1); a right-hand
                // corner on a chart boundary is recomputed with this texel's chart.
                Vertex c[4] = {top[i], top[i + 1], bottom[i + 1], bottom[i]};
                if (chartEdge) {
                    c[1] = vertex({double(i + 1), double(j)}, charts[i]);
                    c[2] = vertex({double(i + 1), double(j + 1)}, charts[i]);
                }
                pieces.clear();
                const Vec2 s0{double(i), double(j)};
                if (partial) {
                    splitPartial(s0, charts[i], pieces);
                } else if (separable_) {
                    distribute(s0, 1.0, charts[i], c, 1.0, 0, pieces, &centre);
                } else {
                    distribute(s0, 1.0, charts[i], c, 1.0, 0, pieces);
                }
                flush();
                for (const Piece& p : pieces) put(p.cell, om[i] * p.weight);
            }
            flush();
        }
    }

    // The shared symmetries the scatter uses: those of a one-chart source that map its rows
    // onto rows (a subgroup: lat-long <-> cube keeps all 16, a light probe its mirrors),
    // where the output's texel maps are known for every chart. Identity first.
    void setSymmetries(std::vector<GridSymmetry> all) {
        syms_.clear();
        if (multiChart_ || all.size() > 32) all.resize(1);
        for (const GridSymmetry& g : all)
            if (g.src[0].a[0][1] == 0 && g.src[0].a[1][0] == 0) syms_.push_back(g);
        // Per row: the symmetries that keep it (those that move it elsewhere decide the
        // row: a lower image row means the row is not first of its orbits).
        const int h = from_.height(), w = from_.width();
        rowFirst_.assign(h, 1);
        rowKey_.assign(h, 0);
        for (int j = 0; j < h; ++j)
            for (size_t g = 1; g < syms_.size(); ++g) {
                const TexelMap& m = syms_[g].src[0];
                const int oj = m.a[1][1] * j + m.t[1];
                if (oj < j) rowFirst_[j] = 0;
                if (oj == j) rowKey_[j] |= 1u << g;
            }
        // The first-of-orbit columns for each set of row-keeping symmetries.
        columnMasks_.clear();
        for (int j = 0; j < h; ++j) {
            if (!rowFirst_[j] || columnMasks_.count(rowKey_[j])) continue;
            std::vector<char> m(w, 1);
            for (int i = 0; i < w; ++i)
                for (size_t g = 1; g < syms_.size(); ++g)
                    if (rowKey_[j] >> g & 1) {
                        int oi, oj;
                        syms_[g].src[0].apply(i, j, &oi, &oj);
                        if (oi < i) m[i] = 0;
                    }
            columnMasks_[rowKey_[j]] = std::move(m);
        }
    }

    // The common case of the slow path, done directly: a straight quadrilateral (under
    // 1/16 pixel, or its centre within kMaxBow of its corners' mean; see distribute) whose
    // corners lie in two neighbouring texels of one chart, both wholly valid, split by the
    // one grid line between them. False for anything else.
    template <typename Put>
    bool splitByOneLine(const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d,
                        const Vertex* centre, double omega, const Put& put) const {
        const Vertex* q[4] = {&a, &b, &c, &d};
        long long lo = a.cell, hi = a.cell;
        for (const Vertex* x : q) {
            if (x->cell < 0) return false;
            lo = std::min(lo, x->cell), hi = std::max(hi, x->cell);
        }
        for (const Vertex* x : q)
            if (x->cell != lo && x->cell != hi) return false;
        const int li = static_cast<int>(lo % ow_), lj = static_cast<int>(lo / ow_);
        const int hiI = static_cast<int>(hi % ow_), hj = static_cast<int>(hi / ow_);
        const int axis = hj == lj && hiI == li + 1 ? 0 : hiI == li && hj == lj + 1 ? 1 : -1;
        if (axis < 0 || chartOf_[lo] != chartOf_[hi] || chartOf_[lo] < 0) return false;
        if (std::isnan(rho_[lo]) || std::isnan(rho_[hi])) return false;
        const Vertex* x0 = q[0];
        double xmin = x0->p.x, xmax = xmin, ymin = x0->p.y, ymax = ymin;
        Polygon poly;
        poly.n = 4;
        for (int k = 0; k < 4; ++k) {
            poly.v[k] = {q[k]->p.x, q[k]->p.y};
            xmin = std::min(xmin, q[k]->p.x), xmax = std::max(xmax, q[k]->p.x);
            ymin = std::min(ymin, q[k]->p.y), ymax = std::max(ymax, q[k]->p.y);
        }
        if (xmax - xmin > 0.0625 || ymax - ymin > 0.0625) {
            if (!centre || xmax - xmin > kMaxQuadExtent || ymax - ymin > kMaxQuadExtent)
                return false;
            const double mx = 0.25 * (a.p.x + b.p.x + c.p.x + d.p.x);
            const double my = 0.25 * (a.p.y + b.p.y + c.p.y + d.p.y);
            if (std::hypot(mx - centre->p.x, my - centre->p.y) > kMaxBow) return false;
        }
        Polygon below;
        clipAxis(poly, axis, axis == 0 ? double(hiI) : double(hj), true, &below);
        Vec2 mAll, mLo{};
        const double all = polygonArea(poly, &mAll);
        const double aLo = below.n >= 3 ? polygonArea(below, &mLo) : 0.0, aHi = all - aLo;
        if (!(all > 0)) return false;
        const Vec2 mHi =
            aHi > 0 ? Vec2{(all * mAll.x - aLo * mLo.x) / aHi, (all * mAll.y - aLo * mLo.y) / aHi}
                    : mAll;
        const double wLo = aLo * density(li, lj, 0, mLo), wHi = aHi * density(hiI, hj, 0, mHi);
        if (!(wLo >= 0 && wHi >= 0 && wLo + wHi > 0)) return false;
        put(static_cast<size_t>(lo), omega * wLo / (wLo + wHi));
        put(static_cast<size_t>(hi), omega * wHi / (wLo + wHi));
        return true;
    }

    // Fixed-point sums of value x solid angle: every addition exact, so the result does
    // not depend on their order.
    void addFixed(std::int64_t* acc, size_t cell, const double* f) const {
        std::int64_t* a = acc + cell * nc_;
        for (int c = 0; c < nc_; ++c) {
            const double x = f[c] * scale_[c];  // rounded half away from zero
            a[c] += static_cast<std::int64_t>(x >= 0 ? x + 0.5 : x - 0.5);
        }
    }

    // The output image from the summed fixed-point accumulators.
    void finish(const std::int64_t* acc, Image& out, int threads) const {
        parallelFor(oh_, threads, [&](int j) {
            std::vector<double> om(ow_);
            to_.rowSolidAngles(j, om.data());
            float* o = out.at(0, j);
            const std::int64_t* a = acc + static_cast<size_t>(j) * ow_ * nc_;
            for (int i = 0; i < ow_; ++i, o += nc_, a += nc_)
                for (int c = 0; c < nc_; ++c)
                    o[c] = om[i] > 0 && scale_[c] > 0
                               ? static_cast<float>(double(a[c]) / (scale_[c] * om[i]))
                               : 0.0f;
        });
    }

  private:
    Vertex vertexAt(Vec3 d) const { return grid_.vertexAt(d); }
    Vertex vertex(Vec2 s, int chart) const { return vertexAt(from_.extendedDirection(s, chart)); }

    // The grid points of source line y, each with the chart of the texel to its right (the
    // last with its left neighbour's).
    // Only the corners of texels with mine[] set.
    void vertexLine(int y, const std::vector<int>& charts, const std::vector<char>& mine,
                    Vertex* out) const {
        const int w = from_.width();
        auto needed = [&](int x) { return (x < w && mine[x]) || (x > 0 && mine[x - 1]); };
        if (separable_) {
            // D = cos(lat) E(x) + sin(lat) N (see setUpSeparableSource).
            const Vec3 d0 = from_.extendedDirection({0.0, double(y)}, 0);
            const double sl = dot(north_, d0), cl = dot(east_[0], d0);
            for (int x = 0; x <= w; ++x)
                if (needed(x)) out[x] = vertexAt(cl * east_[x] + sl * north_);
            return;
        }
        for (int x = 0; x <= w; ++x)
            if (needed(x)) out[x] = vertex({double(x), double(y)}, charts[std::min(x, w - 1)]);
    }

    // Row j's first-of-orbit columns into *mine; false when the row has none.
    bool rowColumns(int j, std::vector<char>* mine) const {
        if (syms_.size() <= 1) return true;  // (mine stays all set)
        if (!rowFirst_[j]) return false;
        *mine = columnMasks_.at(rowKey_[j]);
        return true;
    }

    // A lat-long source's grid directions are D = cos(lat) E(lon) + sin(lat) N in every
    // preset (the formula times a fixed frame, layout.h): E(x) on the equator, N the pole.
    // Computed from the layout itself and checked on a few points; other sources evaluate
    // every grid point.
    void setUpSeparableSource() {
        separable_ = false;
        if (from_.spec().kind != LayoutKind::LatLong) return;
        const int w = from_.width(), h = from_.height();
        east_.resize(w + 1);
        for (int x = 0; x <= w; ++x) east_[x] = from_.extendedDirection({double(x), 0.5 * h}, 0);
        Vec3 n = normalize(cross(east_[0], east_[w / 4]));
        if (dot(n, from_.extendedDirection({0.5 * w, 0.25 * h}, 0)) < 0) n = -1.0 * n;
        north_ = n;
        for (int k = 0; k < 7; ++k) {
            const double x = std::fmod(k * 0.37 + 0.05, 1.0) * w;
            const double y = std::floor(std::fmod(k * 0.29 + 0.02, 1.0) * h);
            const int xi = static_cast<int>(x);
            const Vec3 d0 = from_.extendedDirection({0.0, y}, 0);
            const Vec3 s = dot(east_[0], d0) * east_[xi] + dot(north_, d0) * north_;
            if (length(s - from_.extendedDirection({double(xi), y}, 0)) > 1e-12) return;
        }
        separable_ = true;
        // The same at texel centres, for the slow path's straightness check.
        eastMid_.resize(w), rowMid_.resize(h);
        for (int x = 0; x < w; ++x) eastMid_[x] = from_.extendedDirection({x + 0.5, 0.5 * h}, 0);
        for (int y = 0; y < h; ++y) {
            const Vec3 d0 = from_.extendedDirection({0.5, y + 0.5}, 0);
            rowMid_[y] = {dot(eastMid_[0], d0), dot(north_, d0)};
        }
    }

    // The source texel square at s0 (side `size`, source chart sc) whose corners are c[],
    // carrying `share` of its texel: pieces appended with weights summing to `share`.
    void distribute(Vec2 s0, double size, int sc, const Vertex* c, double share, int depth,
                    std::vector<Piece>& pieces, const Vertex* centre = nullptr) const {
        const size_t first = pieces.size();
        const Vec2 mid{s0.x + 0.5 * size, s0.y + 0.5 * size};
        // The square's centre must map to its quadrilateral's bilinear centre (the mean of
        // its corners) within kMaxBow: else its edges are curved enough for their chords to
        // misplace its shares, and it is split.
        // (A quadrilateral under 1/16 output pixel bows by less than kMaxBow wherever the
        // output map's curvature is under 2 per pixel, i.e. except within a pixel of a
        // singular point, where texels are not that small: no centre needed.)
        // The quadrilateral clipped as it is, its pieces scaled to `share`; false (nothing
        // appended) when it cannot be clipped or no piece has weight.
        auto clipped = [&] {
            if (!clip(c, pieces)) return false;
            double sum = 0;
            for (size_t k = first; k < pieces.size(); ++k) sum += pieces[k].weight;
            if (!(sum > 0)) {
                pieces.resize(first);
                return false;
            }
            for (size_t k = first; k < pieces.size(); ++k) pieces[k].weight *= share / sum;
            return true;
        };
        if (depth == 0 && TexelGrid::tiny(c) && clipped()) return;
        const Vertex m = centre ? *centre : vertex(mid, sc);
        if ((depth >= kMaxDepth || grid_.straight(c, m)) && clipped()) return;
        if (depth >= kMaxDepth) {
            if (m.cell >= 0) pieces.push_back({static_cast<size_t>(m.cell), share});
            return;
        }
        // 2x2 sub-squares: the 5 new grid points, and shares from the source's own density.
        const double h = 0.5 * size;
        const Vertex e[5] = {vertex({mid.x, s0.y}, sc), vertex({s0.x + size, mid.y}, sc),
                             vertex({mid.x, s0.y + size}, sc), vertex({s0.x, mid.y}, sc), m};
        const Vertex sub[4][4] = {{c[0], e[0], e[4], e[3]},
                                  {e[0], c[1], e[1], e[4]},
                                  {e[4], e[1], c[2], e[2]},
                                  {e[3], e[4], e[2], c[3]}};
        const Vec2 origin[4] = {s0, {mid.x, s0.y}, mid, {s0.x, mid.y}};
        double wts[4], sum = 0;
        for (int k = 0; k < 4; ++k)
            sum += wts[k] = from_.areaElement({origin[k].x + 0.5 * h, origin[k].y + 0.5 * h});
        for (int k = 0; k < 4; ++k)
            distribute(origin[k], h, sc, sub[k], sum > 0 ? share * wts[k] / sum : 0.25 * share,
                       depth + 1, pieces);
    }

    // A texel partly outside the source's valid region: 8x8 sub-texels, those whose centre
    // is valid sharing the texel by their area elements.
    void splitPartial(Vec2 s0, int sc, std::vector<Piece>& pieces) const {
        constexpr int kSub = 8;
        const double h = 1.0 / kSub;
        double wts[kSub][kSub], sum = 0;
        for (int b = 0; b < kSub; ++b)
            for (int a = 0; a < kSub; ++a) {
                const Vec2 m{s0.x + (a + 0.5) * h, s0.y + (b + 0.5) * h};
                wts[b][a] = from_.inside(m) ? from_.areaElement(m) : 0.0;
                sum += wts[b][a];
            }
        if (!(sum > 0)) {  // a sliver: whole to the output texel of its valid point
            const Vertex m = vertex(from_.nearestValid({s0.x + 0.5, s0.y + 0.5}), sc);
            if (m.cell >= 0) pieces.push_back({static_cast<size_t>(m.cell), 1.0});
            return;
        }
        Vertex grid[kSub + 1][kSub + 1];
        for (int b = 0; b <= kSub; ++b)
            for (int a = 0; a <= kSub; ++a) grid[b][a] = vertex({s0.x + a * h, s0.y + b * h}, sc);
        for (int b = 0; b < kSub; ++b)
            for (int a = 0; a < kSub; ++a) {
                if (!(wts[b][a] > 0)) continue;
                const Vertex c[4] = {grid[b][a], grid[b][a + 1], grid[b + 1][a + 1],
                                     grid[b + 1][a]};
                distribute({s0.x + a * h, s0.y + b * h}, h, sc, c, wts[b][a] / sum, 3, pieces);
            }
    }

    // The quadrilateral c[] of output positions clipped against the output grid: pieces
    // with unnormalized weights (area x area element) appended; false as TexelGrid::clip.
    bool clip(const Vertex* c, std::vector<Piece>& pieces) const {
        return grid_.clip(c, 4, [&](int i, int j, int ch, const Moments& m) {
            const double rho = density(i, j, ch, {i + 0.5 + m.x / m.a, j + 0.5 + m.y / m.a});
            if (rho > 0) pieces.push_back({static_cast<size_t>(j) * ow_ + i, m.a * rho});
        });
    }

    // The output's solid angle per pixel^2 at m in texel (i, j) of chart ch: linear over
    // the texel, or evaluated (0 outside the valid region) where the texel is partial.
    double density(int i, int j, int ch, Vec2 m) const {
        const size_t k = static_cast<size_t>(j) * ow_ + i;
        if (std::isnan(rho_[k])) {
            Vec3 d;
            return to_.tap(m, ch, &d);
        }
        return rho_[k] + gx_[k] * (m.x - i - 0.5) + gy_[k] * (m.y - j - 0.5);
    }

    const Image& src_;
    const Layout& from_;
    const Layout& to_;
    const TexelGrid grid_;
    const int nc_, ow_, oh_;
    std::vector<double> scale_;
    std::vector<float> rho_, gx_, gy_;
    std::vector<signed char> chartOf_;  // chart of each output texel, -1 outside
    std::vector<GridSymmetry> syms_ = std::vector<GridSymmetry>(1);  // the identity first
    std::vector<char> rowFirst_;    // rows holding first-of-orbit texels
    std::vector<unsigned> rowKey_;  // per row: the symmetries that keep it, as bits
    std::map<unsigned, std::vector<char>> columnMasks_;  // first-of-orbit columns per key
    bool separable_ = false;
    bool multiChart_ = false, maybePartial_ = false;  // of the source
    std::vector<Vec3> east_, eastMid_;
    std::vector<Vec2> rowMid_;  // (cos lat, sin lat) of each row's centre line
    Vec3 north_;
};

}  // namespace

int scatterThreads(const Image& src, const Layout& to, int threads) {
    const size_t inValues = src.pixels.size();
    const size_t outValues = static_cast<size_t>(to.width()) * to.height() * src.channels;
    const size_t budget = inValues * sizeof(float) / 3;
    const size_t outTexels = static_cast<size_t>(to.width()) * to.height();
    const size_t shared = (3 * sizeof(float) + 1) * outTexels;
    return budget > shared
               ? static_cast<int>(std::min<size_t>(threads, (budget - shared) / (8 * outValues)))
               : 0;
}

void scatter(const Image& src, const Layout& from, const Layout& to, std::vector<GridSymmetry> syms,
             const std::vector<double>& maxAbs, int threads, int workers,
             const std::function<void(int, int)>& progress, Image& out) {
    ExactArea ea(src, from, to, threads, maxAbs);
    ea.setSymmetries(std::move(syms));
    const int nc = src.channels;
    const int chunkRows = 8, chunks = (src.height + chunkRows - 1) / chunkRows;
    std::vector<std::vector<std::int64_t>> acc(workers);
    std::atomic<int> next{0};
    parallelFor(workers, workers, [&](int t) {
        acc[t].assign(ea.cells() * nc, 0);
        std::int64_t* a = acc[t].data();
        for (int k; (k = next++) < chunks;) {
            const int j0 = k * chunkRows, j1 = std::min(src.height, j0 + chunkRows);
            ea.rows(j0, j1, [&](size_t cell, const double* f) { ea.addFixed(a, cell, f); });
            progress(j1 - j0, src.height);
        }
    });
    for (int t = 1; t < workers; ++t)
        for (size_t k = 0; k < acc[0].size(); ++k) acc[0][k] += acc[t][k];
    ea.finish(acc[0].data(), out, threads);
}

}  // namespace envmap::resampling

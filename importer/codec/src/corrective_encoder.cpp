// encode_correctives (corrective_encoder.h): a shot's per-frame corrective deltas as the exact
// "pca_residual" stream (sdk/include/oris/corrective_stream.h) and as portable morph targets.
//
// One PCA serves both: the centred frames x 3C matrix X (float32, metres), its frames x frames Gram
// matrix X X^T (double eigen-decomposition), the right singular vectors V = X^T U / sigma (3C x R) and
// the projections X V (frames x R). Every parallel loop runs over chunks whose bounds do not depend on
// the thread count and each chunk writes only its own outputs, so the bytes are the same for any count.
// The frames are never all in memory: each pass reads its chunk from the CorrectiveFrames source and
// centres it there; the errors' p99 is selected exactly in two passes (a histogram of the float bits).
#include "oris/importer/codec/corrective_encoder.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal): build_corrective_stream
#include "oris/corrective_stream.h"
#include "oris/importer/core/error_summary.h"
#include "oris/importer/core/parallel_for.h"

namespace oris::importer {
namespace {

using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kGramTileFrames = 128;       // Gram matrix tiles: 128 x 128 frames
constexpr int kFrameChunk = 8;             // frames per chunk of per-frame work
constexpr int kMeasureChunk = 64;          // frames per chunk of the error measurements (any size gives the same)
constexpr Eigen::Index kFloatChunk = 4096; // of the 3C dimension, per chunk of the basis product
constexpr int kMaxBasisFrames = 1024;      // longer shots take their basis from evenly spaced frames
constexpr double kEigenFloor = 1e-10;      // basis columns need eigenvalue > kEigenFloor x the largest
constexpr int kRankStep = 8;               // ranks tried when options.rank < 0: 0, 8, 16, ...
constexpr int32_t kMaxResidualCode = (1 << 24) - 1;  // |q| bound of the stream's residual entries

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int chunk_count(Eigen::Index n, Eigen::Index chunk) { return int((n + chunk - 1) / chunk); }

}  // namespace

float residual_grid_step_m(double tolerance_mm) {
  return float(2e-3 * tolerance_mm / std::sqrt(3.0) * 0.999);
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("encode_correctives: " + what);
}

void check_arguments(const std::vector<uint32_t>& vertices, int frame_count, size_t floats,
                     const CorrectiveEncodeOptions& o) {
  require(!vertices.empty() && vertices.size() <= CorrectiveStream::kMaxVertices,
          "expected 1 .. 2^24 corrective vertices, got " + std::to_string(vertices.size()));
  for (size_t i = 1; i < vertices.size(); ++i)
    require(vertices[i] > vertices[i - 1], "vertices[" + std::to_string(i) + "]: expected strictly increasing indices");
  require(frame_count >= 1 && uint32_t(frame_count) <= CorrectiveStream::kMaxFrames,
          "frame_count: expected 1 .. 2^24, got " + std::to_string(frame_count));
  require(floats == vertices.size() * 3, "frames: expected C x 3 = " + std::to_string(vertices.size() * 3) +
                                             " floats a frame, got " + std::to_string(floats));
  const int max_rank = int(CorrectiveStream::kMaxRank);
  require(std::isfinite(o.tolerance_mm) && o.tolerance_mm > 0, "tolerance_mm: expected a finite value > 0");
  require(std::isnormal(residual_grid_step_m(o.tolerance_mm)),
          "tolerance_mm: too small for a float32 grid step");
  require(o.max_rank >= 0 && o.max_rank <= max_rank, "max_rank: expected 0 .. 1024");
  require(o.rank >= -1 && o.rank <= max_rank, "rank: expected -1 (pick) or 0 .. 1024");
  require(std::isfinite(o.int8_budget_mm) && o.int8_budget_mm >= 0, "int8_budget_mm: expected a finite value >= 0");
  require(std::isfinite(o.portable_tolerance_mm) && o.portable_tolerance_mm > 0,
          "portable_tolerance_mm: expected a finite value > 0");
  require(o.max_portable_rank >= 0 && o.max_portable_rank <= max_rank, "max_portable_rank: expected 0 .. 1024");
  require(o.portable_vertex_threshold > 0 && o.portable_vertex_threshold <= 1,
          "portable_vertex_threshold: expected a fraction in (0, 1]");
  require(o.threads >= 1 && o.threads <= 1024, "threads: expected 1 .. 1024");
}

// Frames [f0, f0 + m) of the source into `out` (m x 3C), minus `mean` when it is given.
void read_frames(const CorrectiveFrames& frames, Eigen::Index f0, Eigen::Index m, const std::vector<float>* mean,
                 RowMatrixF& out) {
  const Eigen::Index n = Eigen::Index(frames.floats_per_frame());
  out.resize(m, n);
  frames.read(int(f0), int(m), out.data());
  if (mean) out.rowwise() -= Eigen::Map<const Eigen::RowVectorXf>(mean->data(), n);
}

// The max and the p99 (nearest rank, error_summary.h: 0-based index ceil(0.99 n) - 1 in increasing
// order) of n non-negative float errors that produce(chunk, errors) makes twice, chunk by chunk,
// without their being stored: pass 0 counts them by their top 16 bits (a non-negative float's bits
// order as it does), pass 1 counts the low 16 bits of those in the bucket that holds the rank.
template <typename Produce>
void streamed_max_p99(int chunks, int threads, uint64_t n, const Produce& produce, double& max_mm, double& p99_mm) {
  if (n == 0) return;
  uint64_t target = nearest_rank_index(n, 0.99);
  std::vector<uint64_t> counts(65536, 0);
  std::mutex merge;
  uint32_t largest = 0;
  uint32_t bucket = 0;
  for (int pass = 0; pass < 2; ++pass) {
    std::fill(counts.begin(), counts.end(), 0);
    parallel_for(chunks, threads, [&](int chunk) {
      std::vector<float> errors;
      produce(chunk, errors);
      std::vector<uint32_t> local(65536, 0);
      uint32_t local_max = 0;
      for (const float e : errors) {
        uint32_t bits;
        std::memcpy(&bits, &e, sizeof bits);
        local_max = std::max(local_max, bits);
        if (pass == 0) {
          ++local[bits >> 16];
        } else if ((bits >> 16) == bucket) {
          ++local[bits & 0xffffu];
        }
      }
      const std::lock_guard<std::mutex> lock(merge);
      largest = std::max(largest, local_max);
      for (size_t i = 0; i < local.size(); ++i) counts[i] += local[i];
    });
    // The first index whose cumulative count passes the rank (in pass 1: the rank within the bucket).
    uint64_t cumulative = 0;
    uint32_t found = 0;
    for (uint32_t i = 0; i < 65536; ++i) {
      if (cumulative + counts[i] > target) {
        found = i;
        break;
      }
      cumulative += counts[i];
    }
    if (pass == 0) {
      bucket = found;
      target -= cumulative;  // the values in lower buckets
    } else {
      const uint32_t bits = (bucket << 16) | found;
      float value;
      std::memcpy(&value, &bits, sizeof value);
      p99_mm = value;
    }
  }
  float value;
  std::memcpy(&value, &largest, sizeof value);
  max_mm = value;
}

float error_mm(const float* a, const float* b) {
  const double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
  return float(std::sqrt(dx * dx + dy * dy + dz * dz) * 1e3);
}

// ---------------------------------------------------------------------------------------------------
// The shot's PCA.

struct ShotPca {
  std::vector<float> mean;  // 3C, metres (as stored in the stream)
  Eigen::MatrixXf basis;    // 3C x R: right singular vectors, by decreasing singular value
  Eigen::MatrixXf coefficients;  // frames x R: centred frames x basis
};

// Lower-triangular tiles of x x^T (x: n x 3C), each a float product of fixed size; double result.
Eigen::MatrixXd gram_matrix(const RowMatrixF& x, int threads) {
  const Eigen::Index n = x.rows();
  const int tiles = chunk_count(n, kGramTileFrames);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < tiles; ++i)
    for (int j = 0; j <= i; ++j) pairs.emplace_back(i, j);
  Eigen::MatrixXd gram(n, n);
  parallel_for(int(pairs.size()), threads, [&](int p) {
    const auto [i, j] = pairs[size_t(p)];
    const Eigen::Index r0 = Eigen::Index(i) * kGramTileFrames, c0 = Eigen::Index(j) * kGramTileFrames;
    const Eigen::Index rows = std::min<Eigen::Index>(kGramTileFrames, n - r0);
    const Eigen::Index cols = std::min<Eigen::Index>(kGramTileFrames, n - c0);
    const Eigen::MatrixXf tile = x.middleRows(r0, rows) * x.middleRows(c0, cols).transpose();
    gram.block(r0, c0, rows, cols) = tile.cast<double>();
    if (i != j) gram.block(c0, r0, cols, rows) = tile.transpose().cast<double>();
  });
  return gram;
}

// The mean and up to `wanted` basis columns (fewer when the shot has fewer frames or fewer directions
// with a non-negligible singular value), and every frame's coefficients.
ShotPca shot_pca(const CorrectiveFrames& frames, int wanted, int threads) {
  ShotPca pca;
  const int frame_count = frames.frame_count();
  const size_t floats = frames.floats_per_frame();
  const Eigen::Index n = Eigen::Index(floats);
  // The mean (frames summed in order, in double), checking every value is finite.
  std::vector<double> sum(floats, 0.0);
  RowMatrixF chunk;
  for (int f0 = 0; f0 < frame_count; f0 += kFrameChunk) {
    const int m = std::min(kFrameChunk, frame_count - f0);
    read_frames(frames, f0, m, nullptr, chunk);
    for (int f = 0; f < m; ++f)
      for (size_t j = 0; j < floats; ++j) {
        const float value = chunk(f, Eigen::Index(j));
        if (!std::isfinite(value))
          require(false, "deltas[" + std::to_string(size_t(f0 + f) * floats + j) + "]: expected a finite value");
        sum[j] += double(value);
      }
  }
  pca.mean.resize(floats);
  for (size_t j = 0; j < floats; ++j) pca.mean[j] = float(sum[j] / frame_count);
  std::vector<double>().swap(sum);

  // Basis frames: all of them, or kMaxBasisFrames evenly spaced ones, centred.
  const int basis_frames = std::min(frame_count, kMaxBasisFrames);
  RowMatrixF xb;
  if (basis_frames < frame_count) {
    xb.resize(basis_frames, n);
    RowMatrixF one;
    for (int i = 0; i < basis_frames; ++i) {
      read_frames(frames, Eigen::Index(int64_t(i) * (frame_count - 1) / (basis_frames - 1)), 1, &pca.mean, one);
      xb.row(i) = one.row(0);
    }
  } else {
    read_frames(frames, 0, frame_count, &pca.mean, xb);
  }

  int rank = std::min(wanted, basis_frames - 1);
  Eigen::MatrixXf scaled_u(basis_frames, 0);  // left singular vectors / sigma
  if (rank > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram_matrix(xb, threads));  // ascending
    const Eigen::VectorXd& lambda = eigen.eigenvalues();
    const double largest = lambda(basis_frames - 1);
    int kept = 0;
    while (kept < rank && largest > 0 && lambda(basis_frames - 1 - kept) > kEigenFloor * largest) ++kept;
    rank = kept;
    scaled_u.resize(basis_frames, rank);
    for (int k = 0; k < rank; ++k) {
      const Eigen::Index col = basis_frames - 1 - k;
      scaled_u.col(k) = (eigen.eigenvectors().col(col) / std::sqrt(lambda(col))).cast<float>();
    }
  }
  rank = std::max(rank, 0);
  pca.basis.resize(n, rank);
  pca.coefficients.resize(frame_count, rank);
  if (rank == 0) return pca;
  parallel_for(chunk_count(n, kFloatChunk), threads, [&](int c) {
    const Eigen::Index j0 = Eigen::Index(c) * kFloatChunk, m = std::min(kFloatChunk, n - j0);
    pca.basis.middleRows(j0, m) = xb.middleCols(j0, m).transpose() * scaled_u;
  });
  RowMatrixF().swap(xb);
  parallel_for(chunk_count(frame_count, kFrameChunk), threads, [&](int c) {
    const Eigen::Index f0 = Eigen::Index(c) * kFrameChunk, m = std::min<Eigen::Index>(kFrameChunk, frame_count - f0);
    RowMatrixF centred;
    read_frames(frames, f0, m, &pca.mean, centred);
    pca.coefficients.middleRows(f0, m) = centred * pca.basis;
  });
  return pca;
}

// ---------------------------------------------------------------------------------------------------
// The exact stream.

// Every basis column quantized both ways (int16 and int8, a float scale each). A rank-r stream keeps
// columns 0 .. int16_columns(r)-1 as int16 and the rest as int8.
struct StoredBasis {
  int columns = 0;                     // R: the most any candidate uses
  std::vector<char> needs16;           // R: int8 would move a component by more than the budget
  std::vector<float> scale16, scale8;  // R: metres per integer unit
  std::vector<int16_t> basis16;        // R x 3C, column-major
  std::vector<int8_t> basis8;          // R x 3C
  Eigen::MatrixXf values16, values8;   // 3C x R: what the decoder multiplies by

  // The first multiple of 4 past the last column (of the first r) that needs int16, at most r.
  int int16_columns(int r) const {
    int last = -1;
    for (int k = 0; k < r; ++k)
      if (needs16[size_t(k)]) last = k;
    return std::min(r, (last + 4) / 4 * 4);
  }
};

StoredBasis store_basis(const ShotPca& pca, int columns, double int8_budget_m) {
  StoredBasis s;
  s.columns = columns;
  const Eigen::Index n = pca.basis.rows();
  s.needs16.resize(size_t(columns));
  s.scale16.resize(size_t(columns));
  s.scale8.resize(size_t(columns));
  s.basis16.resize(size_t(n) * size_t(columns));
  s.basis8.resize(size_t(n) * size_t(columns));
  s.values16.resize(n, columns);
  s.values8.resize(n, columns);
  for (int k = 0; k < columns; ++k) {
    const float largest = std::max(pca.basis.col(k).cwiseAbs().maxCoeff(), 1e-30f);
    const double max_coefficient = pca.coefficients.col(k).cwiseAbs().maxCoeff();
    s.needs16[size_t(k)] = max_coefficient * (double(largest) / 127.0) * 0.5 > int8_budget_m;
    const float scale16 = largest / 32767.0f, scale8 = largest / 127.0f;
    s.scale16[size_t(k)] = scale16;
    s.scale8[size_t(k)] = scale8;
    for (Eigen::Index j = 0; j < n; ++j) {
      const size_t at = size_t(k) * size_t(n) + size_t(j);
      const long q16 = std::clamp(std::lround(pca.basis(j, k) / scale16), -32767L, 32767L);
      const long q8 = std::clamp(std::lround(pca.basis(j, k) / scale8), -127L, 127L);
      s.basis16[at] = int16_t(q16);
      s.basis8[at] = int8_t(q8);
      s.values16(j, k) = float(q16) * scale16;
      s.values8(j, k) = float(q8) * scale8;
    }
  }
  return s;
}

// One candidate stream: its rank, its coefficients and its residual.
struct Candidate {
  int rank = 0;
  int int16_columns = 0;
  std::vector<float> coefficients;  // frames x rank
  std::vector<uint32_t> offsets;    // frames + 1
  std::vector<uint8_t> residual;
  size_t size = 0;                  // bytes of the whole stream
};

struct ExactInputs {
  int frame_count = 0;
  size_t floats = 0;  // 3C
  const CorrectiveFrames* frames = nullptr;
  const ShotPca* pca = nullptr;
  const StoredBasis* stored = nullptr;
  Eigen::MatrixXd projections16, projections8;  // R x frames: values16^T centred^T, values8^T centred^T
  float grid_step_m = 0;
  int threads = 1;
};

// The candidate's stream; without its residual (for decode_frame_base) when with_residual is false.
std::string build_stream(const ExactInputs& in, const Candidate& c, bool with_residual) {
  const size_t floats = in.floats;
  const StoredBasis& s = *in.stored;
  const size_t r16 = size_t(c.int16_columns), r = size_t(c.rank);
  std::vector<float> scale(r);
  for (size_t k = 0; k < r; ++k) scale[k] = k < r16 ? s.scale16[k] : s.scale8[k];
  const std::vector<int16_t> basis16(s.basis16.begin(), s.basis16.begin() + std::ptrdiff_t(r16 * floats));
  const std::vector<int8_t> basis8(s.basis8.begin() + std::ptrdiff_t(r16 * floats),
                                   s.basis8.begin() + std::ptrdiff_t(r * floats));
  if (with_residual)
    return build_corrective_stream(uint32_t(in.frame_count), uint32_t(floats / 3), uint32_t(c.int16_columns),
                                   in.grid_step_m, in.pca->mean, scale, basis16, basis8, c.coefficients, c.offsets,
                                   c.residual);
  // Without residual: every frame's span is one varint 0 (no entries).
  std::vector<uint32_t> offsets(size_t(in.frame_count) + 1);
  for (size_t f = 0; f < offsets.size(); ++f) offsets[f] = uint32_t(f);
  return build_corrective_stream(uint32_t(in.frame_count), uint32_t(floats / 3), uint32_t(c.int16_columns),
                                 in.grid_step_m, in.pca->mean, scale, basis16, basis8, c.coefficients, offsets,
                                 std::vector<uint8_t>(size_t(in.frame_count), 0));
}

CorrectiveStream parse_or_throw(const std::string& bytes) {
  CorrectiveStream stream;
  std::string error;
  if (!stream.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error))
    throw std::runtime_error("encode_correctives: the built stream does not parse: " + error);
  return stream;
}

// Coefficients (least squares against the stored basis) and each frame's residual rounded against
// what the runtime decodes without it. Without keep_residual only the residual's size is kept (a rank
// being tried: a low rank's residual can be many times the chosen stream).
Candidate make_candidate(const ExactInputs& in, int rank, bool keep_residual) {
  Candidate c;
  c.rank = rank;
  c.int16_columns = in.stored->int16_columns(rank);
  c.coefficients.resize(size_t(in.frame_count) * size_t(rank));
  if (rank > 0) {
    // Least squares against this rank's stored basis S: (S^T S) c = S^T (x - mean), in double.
    const StoredBasis& s = *in.stored;
    Eigen::MatrixXd stored(s.values16.rows(), rank);
    Eigen::MatrixXd rhs(rank, in.frame_count);
    for (int k = 0; k < rank; ++k) {
      const bool wide = k < c.int16_columns;
      stored.col(k) = (wide ? s.values16 : s.values8).col(k).cast<double>();
      rhs.row(k) = (wide ? in.projections16 : in.projections8).row(k);
    }
    const Eigen::MatrixXd normal = stored.transpose() * stored;
    const Eigen::MatrixXd solved = normal.ldlt().solve(rhs);
    for (int f = 0; f < in.frame_count; ++f)
      for (int k = 0; k < rank; ++k) {
        const float value = float(solved(k, f));
        if (!std::isfinite(value)) throw std::runtime_error("encode_correctives: non-finite PCA coefficient");
        c.coefficients[size_t(f) * size_t(rank) + size_t(k)] = value;
      }
  }
  const std::string base_bytes = build_stream(in, c, false);
  const CorrectiveStream base_stream = parse_or_throw(base_bytes);

  const int chunks = chunk_count(in.frame_count, kFrameChunk);
  std::vector<std::vector<uint8_t>> chunk_bytes(static_cast<size_t>(chunks));
  std::vector<uint32_t> frame_bytes(size_t(in.frame_count), 0);
  const double step = double(in.grid_step_m);
  parallel_for(chunks, in.threads, [&](int chunk) {
    std::vector<float> base(in.floats);
    std::vector<int32_t> q(in.floats);
    std::vector<uint8_t>& bytes = chunk_bytes[size_t(chunk)];
    const int f0 = chunk * kFrameChunk, f1 = std::min(in.frame_count, (chunk + 1) * kFrameChunk);
    RowMatrixF targets;
    read_frames(*in.frames, f0, f1 - f0, nullptr, targets);
    for (int f = f0; f < f1; ++f) {
      if (!base_stream.decode_frame_base(f, base.data()))
        throw std::runtime_error("encode_correctives: decode_frame_base failed on frame " + std::to_string(f));
      const float* target = targets.data() + size_t(f - f0) * in.floats;
      for (size_t j = 0; j < in.floats; ++j) {
        const double units = std::round((double(target[j]) - double(base[j])) / step);
        if (!(std::abs(units) <= kMaxResidualCode))
          throw std::invalid_argument("encode_correctives: tolerance_mm too small for these deltas (a residual needs " +
                                      std::to_string(units) + " grid steps, at most 2^24 - 1 fit)");
        q[j] = int32_t(units);
      }
      if (!keep_residual) bytes.clear();
      const size_t before = bytes.size();
      append_frame_residual(q, bytes);
      frame_bytes[size_t(f)] = uint32_t(bytes.size() - before);
    }
  });
  size_t total = 0;
  for (const uint32_t bytes : frame_bytes) total += bytes;
  if (total > std::numeric_limits<uint32_t>::max())
    throw std::invalid_argument("encode_correctives: the residual exceeds 4 GiB (tolerance_mm too small)");
  if (keep_residual) {
    c.residual.reserve(total);
    for (auto& bytes : chunk_bytes) {
      c.residual.insert(c.residual.end(), bytes.begin(), bytes.end());
      std::vector<uint8_t>().swap(bytes);
    }
  }
  c.offsets.assign(size_t(in.frame_count) + 1, 0);
  for (int f = 0; f < in.frame_count; ++f) c.offsets[size_t(f) + 1] = c.offsets[size_t(f)] + frame_bytes[size_t(f)];
  c.size = base_bytes.size() - size_t(in.frame_count) + total;
  return c;
}

void encode_exact(const CorrectiveFrames& frames, const ShotPca& pca, const CorrectiveEncodeOptions& options,
                  EncodedCorrectives& out) {
  const int frame_count = frames.frame_count();
  const size_t floats = frames.floats_per_frame();
  const int available = int(pca.basis.cols());
  const int largest = std::min(options.rank >= 0 ? options.rank : options.max_rank, available);
  const StoredBasis stored = store_basis(pca, largest, options.int8_budget_mm * 1e-3);

  ExactInputs in;
  in.frame_count = frame_count;
  in.floats = floats;
  in.frames = &frames;
  in.pca = &pca;
  in.stored = &stored;
  in.grid_step_m = residual_grid_step_m(options.tolerance_mm);
  in.threads = options.threads;
  Eigen::MatrixXf projections16(largest, frame_count), projections8(largest, frame_count);
  parallel_for(chunk_count(frame_count, kFrameChunk), options.threads, [&](int c) {
    const Eigen::Index f0 = Eigen::Index(c) * kFrameChunk, m = std::min<Eigen::Index>(kFrameChunk, frame_count - f0);
    RowMatrixF centred;
    read_frames(frames, f0, m, &pca.mean, centred);
    projections16.middleCols(f0, m) = (centred * stored.values16).transpose();
    projections8.middleCols(f0, m) = (centred * stored.values8).transpose();
  });
  in.projections16 = projections16.cast<double>();
  in.projections8 = projections8.cast<double>();

  std::vector<int> ranks;
  if (options.rank >= 0) {
    ranks.push_back(largest);
  } else {
    for (int r = 0; r < largest; r += kRankStep) ranks.push_back(r);
    ranks.push_back(largest);
  }
  Candidate best;
  bool have_best = false;
  size_t previous = 0;
  int growing = 0;
  for (size_t i = 0; i < ranks.size(); ++i) {
    Candidate c = make_candidate(in, ranks[i], ranks.size() == 1);
    growing = (i > 0 && c.size > previous) ? growing + 1 : 0;
    previous = c.size;
    if (!have_best || c.size < best.size) {
      best = std::move(c);
      have_best = true;
    }
    if (growing >= 2) break;
  }
  if (ranks.size() != 1) best = make_candidate(in, best.rank, true);  // the tried ranks kept sizes only

  out.stream = build_stream(in, best, true);
  out.rank = best.rank;
  out.int16_columns = best.int16_columns;
  out.residual_bytes = best.residual.size();

  // Measure: decode every frame as the runtime does (twice: streamed_max_p99).
  const CorrectiveStream stream = parse_or_throw(out.stream);
  const size_t count = floats / 3;
  const auto produce = [&](int chunk, std::vector<float>& errors) {
    std::vector<float> decoded(floats);
    const int f0 = chunk * kMeasureChunk, f1 = std::min(frame_count, (chunk + 1) * kMeasureChunk);
    RowMatrixF targets;
    read_frames(frames, f0, f1 - f0, nullptr, targets);
    errors.resize(size_t(f1 - f0) * count);
    for (int f = f0; f < f1; ++f) {
      if (!stream.decode_frame(f, decoded.data()))
        throw std::runtime_error("encode_correctives: decode_frame failed on frame " + std::to_string(f));
      const float* target = targets.data() + size_t(f - f0) * floats;
      for (size_t i = 0; i < count; ++i)
        errors[size_t(f - f0) * count + i] = error_mm(decoded.data() + 3 * i, target + 3 * i);
    }
  };
  streamed_max_p99(chunk_count(frame_count, kMeasureChunk), options.threads, uint64_t(frame_count) * count, produce,
                   out.max_error_mm, out.p99_error_mm);
  if (out.max_error_mm > options.tolerance_mm)
    throw std::runtime_error("encode_correctives: measured error " + std::to_string(out.max_error_mm) +
                             " mm exceeds tolerance_mm " + std::to_string(options.tolerance_mm));
}

// ---------------------------------------------------------------------------------------------------
// The portable targets.

// A viewer's float32 evaluation of frame f on the K vertices: offset + sum_k weight_k target_k.
void evaluate_portable(const PortableCorrectiveTargets& p, int frame, size_t targets, float* out) {
  const size_t k_floats = p.deltas[0].size();
  const float* w = p.weights.data() + size_t(frame) * targets;
  for (size_t j = 0; j < k_floats; ++j) out[j] = w[0] * p.deltas[0][j];
  for (size_t t = 1; t < targets; ++t) {
    const float* d = p.deltas[t].data();
    const float wt = w[t];
    for (size_t j = 0; j < k_floats; ++j) out[j] += wt * d[j];
  }
}

// Every corrective vertex's largest delta over the shot (m).
std::vector<double> largest_delta_norms(const CorrectiveFrames& frames, size_t count) {
  const int frame_count = frames.frame_count();
  const size_t floats = count * 3;
  std::vector<double> largest_norm(count, 0.0);
  RowMatrixF chunk;
  for (int f0 = 0; f0 < frame_count; f0 += kMeasureChunk) {
    const int m = std::min(kMeasureChunk, frame_count - f0);
    read_frames(frames, f0, m, nullptr, chunk);
    for (int f = 0; f < m; ++f) {
      const float* x = chunk.data() + size_t(f) * floats;
      for (size_t i = 0; i < count; ++i) {
        const double n2 =
            double(x[3 * i]) * x[3 * i] + double(x[3 * i + 1]) * x[3 * i + 1] + double(x[3 * i + 2]) * x[3 * i + 2];
        largest_norm[i] = std::max(largest_norm[i], std::sqrt(n2));
      }
    }
  }
  return largest_norm;
}

// K: the vertices whose delta ever exceeds the threshold (indices into the C corrective vertices), and
// the largest delta of the others (m), which is their error with zero targets.
struct PortableVertices {
  std::vector<size_t> kept;
  double outside_max_m = 0;
};

PortableVertices portable_vertices(const std::vector<double>& largest_norm, double threshold_m) {
  PortableVertices k;
  for (size_t i = 0; i < largest_norm.size(); ++i) {
    if (largest_norm[i] > threshold_m) {
      k.kept.push_back(i);
    } else {
      k.outside_max_m = std::max(k.outside_max_m, largest_norm[i]);
    }
  }
  return k;
}

// Every rank's target, weights and offset (they depend on the PCA alone): target_k = (hi_k - lo_k) b_k
// on K, weight_fk = (c_fk - lo_k) / (hi_k - lo_k), offset(P) = mean + sum_{k<P} lo_k b_k (double).
struct PortableRanks {
  std::vector<std::vector<float>> targets;         // max_rank x 3K
  std::vector<std::vector<float>> target_weights;  // max_rank x frames
  std::vector<std::vector<float>> offsets_f;       // max_rank + 1 x 3K: float(offset(P))
};

PortableRanks portable_ranks(const ShotPca& pca, const std::vector<size_t>& kept, int max_rank, int frame_count) {
  const size_t k_floats = kept.size() * 3;
  PortableRanks ranks;
  std::vector<std::vector<float>>& targets = ranks.targets;
  std::vector<std::vector<float>>& target_weights = ranks.target_weights;
  std::vector<std::vector<float>>& offsets_f = ranks.offsets_f;
  targets.assign(static_cast<size_t>(max_rank), std::vector<float>(k_floats));
  target_weights.assign(static_cast<size_t>(max_rank), std::vector<float>(static_cast<size_t>(frame_count)));
  offsets_f.assign(static_cast<size_t>(max_rank) + 1, std::vector<float>(k_floats));
  std::vector<double> offset(k_floats);
  for (size_t a = 0; a < kept.size(); ++a)
    for (size_t c = 0; c < 3; ++c) offset[3 * a + c] = pca.mean[3 * kept[a] + c];
  for (int rank = 0; rank <= max_rank; ++rank) {
    for (size_t j = 0; j < k_floats; ++j) offsets_f[size_t(rank)][j] = float(offset[j]);
    if (rank == max_rank) break;
    const auto column = pca.coefficients.col(rank);
    const double lo = column.minCoeff(), range = double(column.maxCoeff()) - lo;
    std::vector<float>& target = targets[size_t(rank)];
    for (size_t a = 0; a < kept.size(); ++a)
      for (size_t c = 0; c < 3; ++c) {
        const double b = pca.basis(Eigen::Index(3 * kept[a] + c), rank);
        target[3 * a + c] = float(range * b);
        offset[3 * a + c] += lo * b;
      }
    std::vector<float>& weights = target_weights[size_t(rank)];
    for (int f = 0; f < frame_count; ++f) {
      const double w = range > 0 ? (double(column(f)) - lo) / range : 0.0;
      weights[size_t(f)] = std::clamp(float(w), 0.0f, 1.0f);
    }
  }
  return ranks;
}

// The viewer's error at rank P, max over frames and K (m): remaining_f = x_f - sum_{k<P} weight_fk
// target_k (float32, in k order), error = offset(P) - remaining. Ranks p0 .. p1 in one pass over the frames.
std::vector<double> portable_errors_m(const CorrectiveFrames& frames, const std::vector<size_t>& kept,
                                      const PortableRanks& by_rank, size_t floats, int threads, int p0, int p1) {
  const int frame_count = frames.frame_count();
  const int chunks = chunk_count(frame_count, kFrameChunk);
  const size_t k_floats = kept.size() * 3;
  const std::vector<std::vector<float>>& targets = by_rank.targets;
  const std::vector<std::vector<float>>& target_weights = by_rank.target_weights;
  const std::vector<std::vector<float>>& offsets_f = by_rank.offsets_f;
  const size_t ranks = size_t(p1 - p0 + 1);
  std::vector<float> chunk_max(size_t(chunks) * ranks, 0.0f);
  parallel_for(chunks, threads, [&](int chunk) {
    const int f0 = chunk * kFrameChunk, f1 = std::min(frame_count, (chunk + 1) * kFrameChunk);
    RowMatrixF x;
    read_frames(frames, f0, f1 - f0, nullptr, x);
    std::vector<float> r(k_floats);
    float* worst = chunk_max.data() + size_t(chunk) * ranks;
    for (int f = f0; f < f1; ++f) {
      const float* xf = x.data() + size_t(f - f0) * floats;
      for (size_t a = 0; a < kept.size(); ++a)
        for (size_t c = 0; c < 3; ++c) r[3 * a + c] = xf[3 * kept[a] + c];
      for (int p = 0; p <= p1; ++p) {
        if (p > 0) {
          const float w = target_weights[size_t(p - 1)][size_t(f)];
          const float* t = targets[size_t(p - 1)].data();
          for (size_t j = 0; j < k_floats; ++j) r[j] -= w * t[j];
        }
        if (p < p0) continue;
        const float* o = offsets_f[size_t(p)].data();
        float& m = worst[p - p0];
        for (size_t j = 0; j < k_floats; j += 3) {
          const float d0 = o[j] - r[j], d1 = o[j + 1] - r[j + 1], d2 = o[j + 2] - r[j + 2];
          m = std::max(m, d0 * d0 + d1 * d1 + d2 * d2);
        }
      }
    }
  });
  std::vector<double> result(ranks, 0.0);
  for (size_t p = 0; p < ranks; ++p) {
    float m = 0;
    for (int chunk = 0; chunk < chunks; ++chunk) m = std::max(m, chunk_max[size_t(chunk) * ranks + p]);
    result[p] = std::sqrt(double(m));
  }
  return result;
}

// P: the smallest rank whose error is within the tolerance (max_rank if none is), a window of ranks a pass.
int portable_rank(const CorrectiveFrames& frames, const PortableVertices& k, const PortableRanks& ranks, size_t floats,
                  int max_rank, double tolerance_m, int threads) {
  constexpr int kRankWindow = 16;
  int rank = max_rank;
  for (int p0 = 0; p0 <= max_rank && rank == max_rank; p0 += kRankWindow) {
    const int p1 = std::min(max_rank, p0 + kRankWindow - 1);
    const std::vector<double> window = k.kept.empty() ? std::vector<double>(size_t(p1 - p0 + 1), 0.0)
                                                      : portable_errors_m(frames, k.kept, ranks, floats, threads, p0, p1);
    for (int p = p0; p <= p1; ++p)
      if (std::max(k.outside_max_m, window[size_t(p - p0)]) <= tolerance_m) {
        rank = p;
        break;
      }
  }
  return rank;
}

// The stored targets and weights: the offset at rank P (weight 1) and P targets.
void store_portable(PortableRanks& ranks, int rank, int frame_count, PortableCorrectiveTargets& out) {
  const size_t columns = size_t(rank) + 1;
  out.deltas.assign(columns, std::vector<float>());
  out.deltas[0] = ranks.offsets_f[size_t(rank)];
  for (int k = 0; k < rank; ++k) out.deltas[size_t(k) + 1] = std::move(ranks.targets[size_t(k)]);
  out.weights.assign(size_t(frame_count) * columns, 0.0f);
  for (int f = 0; f < frame_count; ++f) {
    out.weights[size_t(f) * columns] = 1.0f;
    for (int k = 0; k < rank; ++k)
      out.weights[size_t(f) * columns + size_t(k) + 1] = ranks.target_weights[size_t(k)][size_t(f)];
  }
}

// Measure exactly as stored, over every frame and all C vertices (twice: streamed_max_p99).
void measure_portable(const CorrectiveFrames& frames, const std::vector<size_t>& kept, size_t count, int threads,
                      PortableCorrectiveTargets& out) {
  const int frame_count = frames.frame_count();
  const size_t floats = count * 3;
  const size_t k_floats = kept.size() * 3;
  const size_t columns = out.deltas.size();
  std::vector<char> in_k(count, 0);
  for (size_t i : kept) in_k[i] = 1;
  const auto produce = [&](int chunk, std::vector<float>& errors) {
    const int f0 = chunk * kMeasureChunk, f1 = std::min(frame_count, (chunk + 1) * kMeasureChunk);
    RowMatrixF x;
    read_frames(frames, f0, f1 - f0, nullptr, x);
    std::vector<float> value(k_floats);
    const float zero[3] = {0, 0, 0};
    errors.resize(size_t(f1 - f0) * count);
    for (int f = f0; f < f1; ++f) {
      evaluate_portable(out, f, columns, value.data());
      const float* xf = x.data() + size_t(f - f0) * floats;
      float* e = errors.data() + size_t(f - f0) * count;
      size_t a = 0;
      for (size_t i = 0; i < count; ++i) e[i] = error_mm(in_k[i] ? value.data() + 3 * a++ : zero, xf + 3 * i);
    }
  };
  streamed_max_p99(chunk_count(frame_count, kMeasureChunk), threads, uint64_t(frame_count) * count, produce,
                   out.max_error_mm, out.p99_error_mm);
}

void encode_portable(const std::vector<uint32_t>& vertices, const CorrectiveFrames& frames, const ShotPca& pca,
                     const CorrectiveEncodeOptions& options, PortableCorrectiveTargets& out) {
  const int frame_count = frames.frame_count();
  const size_t count = vertices.size();
  const size_t floats = count * 3;
  const double tolerance_m = options.portable_tolerance_mm * 1e-3;

  // K: the vertices whose delta ever exceeds portable_vertex_threshold x the tolerance; elsewhere the
  // targets are zero and the error is |delta|.
  const PortableVertices k =
      portable_vertices(largest_delta_norms(frames, count), tolerance_m * options.portable_vertex_threshold);
  out.vertices.clear();
  for (size_t i : k.kept) out.vertices.push_back(vertices[i]);

  const int max_rank = std::min<int>(options.max_portable_rank, int(pca.basis.cols()));
  PortableRanks ranks = portable_ranks(pca, k.kept, max_rank, frame_count);
  const int rank = portable_rank(frames, k, ranks, floats, max_rank, tolerance_m, options.threads);
  store_portable(ranks, rank, frame_count, out);
  measure_portable(frames, k.kept, count, options.threads, out);
}

}  // namespace

EncodedCorrectives encode_correctives(const std::vector<uint32_t>& vertices, int frame_count,
                                      const std::vector<float>& deltas, const CorrectiveEncodeOptions& options) {
  if (frame_count >= 1 && !vertices.empty()) {
    const size_t expected = size_t(frame_count) * vertices.size() * 3;
    require(deltas.size() == expected, "deltas: expected frame_count x C x 3 = " + std::to_string(expected) +
                                           " floats, got " + std::to_string(deltas.size()));
  }
  return encode_correctives(vertices, InMemoryCorrectiveFrames(deltas, frame_count, vertices.size() * 3), options);
}

EncodedCorrectives encode_correctives(const std::vector<uint32_t>& vertices, const CorrectiveFrames& frames,
                                      const CorrectiveEncodeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_arguments(vertices, frames.frame_count(), frames.floats_per_frame(), options);
  const int exact_rank = options.rank >= 0 ? options.rank : options.max_rank;
  const int wanted = std::max(exact_rank, options.portable ? options.max_portable_rank : 0);
  const ShotPca pca = shot_pca(frames, wanted, options.threads);

  EncodedCorrectives out;
  encode_exact(frames, pca, options, out);
  if (options.portable) encode_portable(vertices, frames, pca, options, out.portable);
  out.encode_seconds = seconds_since(start);
  return out;
}

}  // namespace oris::importer

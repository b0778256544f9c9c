// Corrective codec study: the per-frame corrective deltas of a solved performance clip
// (clip.h, frames x C x 3 float32 metres) encoded several ways, side by side. A study: the prototype
// encoders and decoders live in this file. Decoders use the standard library only (Draco excepted:
// it is measured to say where it helps). Needs ORIS_CODEC_CLIP=<clip .glb with correctives>.
//   /ict       the clip as it is (ict-facecap: 335 frames)
//   /ict_long  the clip forward, backward, forward (ict-facecap-long: 1005 frames)
// Each benchmark encodes once outside the timed loop; the timed loop decodes one frame (cycling).
// Counters: bytes_per_frame (every stored byte of the corrective payload / frames; the vertex index
// list, common to every codec, is left out), ratio_to_raw (bytes / (frames x C x 12)), max_err_mm and
// p99_err_mm (per-vertex Euclidean error over all frames x C, millimetres), encode_ms_per_frame.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "oris/gltf/clip.h"

#ifdef ORIS_BENCH_HAVE_DRACO
#include <draco/attributes/geometry_attribute.h>
#include <draco/attributes/point_attribute.h>
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/point_cloud/point_cloud.h>
#endif

namespace {

// Goal: per-vertex Euclidean error <= 0.1 mm. A per-component grid of step s rounds each component by
// at most s / 2, so the Euclidean error is at most s * sqrt(3) / 2; a hair under 0.2 mm / sqrt(3).
constexpr double kGridStepM = 2e-4 / 1.7320508075688772 * 0.999;

// Per-frame corrective deltas on C fixed vertices.
struct Deltas {
  int frames = 0;
  int count = 0;           // C
  std::vector<float> xyz;  // frames x C x 3, metres, frame-major
  size_t frame_floats() const { return size_t(count) * 3; }
  const float* frame(int f) const { return xyz.data() + size_t(f) * frame_floats(); }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------------
// Data: ict (as read) and ict_long (forward, backward, forward).

const Deltas& clip_deltas(const std::string& path) {
  static std::map<std::string, Deltas> cache;
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  const oris::gltf::Clip clip = oris::gltf::read_clip(path);
  if (!clip.correctives) throw std::runtime_error(path + ": clip has no ORIS_corrective_deltas");
  Deltas d;
  d.frames = clip.frame_count;
  d.count = int(clip.correctives->vertices.size());
  d.xyz = clip.correctives->deltas;
  return cache.emplace(path, std::move(d)).first->second;
}

Deltas forward_backward_forward(const Deltas& in) {
  Deltas out;
  out.count = in.count;
  out.frames = 3 * in.frames;
  out.xyz.reserve(in.xyz.size() * 3);
  const size_t n = in.frame_floats();
  for (int f = 0; f < in.frames; ++f) out.xyz.insert(out.xyz.end(), in.frame(f), in.frame(f) + n);
  for (int f = in.frames - 1; f >= 0; --f) out.xyz.insert(out.xyz.end(), in.frame(f), in.frame(f) + n);
  for (int f = 0; f < in.frames; ++f) out.xyz.insert(out.xyz.end(), in.frame(f), in.frame(f) + n);
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Codec interface.

class Codec {
 public:
  virtual ~Codec() = default;
  // Writes frame f's deltas: C x 3 metres.
  virtual void decode_frame(int f, float* out) const = 0;
  size_t bytes = 0;            // total stored payload bytes
  double encode_seconds = 0;   // total encode wall time
  size_t residual_bytes = 0;   // PCA + residual: bytes of the sparse residual stream and its offsets
  size_t residual_vertices = 0;  // PCA + residual: stored (vertex, frame) pairs
  int int8_columns = 0;          // PCA mixed: basis columns stored as int8
};

// Raw float32: the baseline.
class RawCodec : public Codec {
 public:
  explicit RawCodec(const Deltas& d) : floats_(d.frame_floats()) {
    const auto start = std::chrono::steady_clock::now();
    data_ = d.xyz;
    encode_seconds = seconds_since(start);
    bytes = data_.size() * sizeof(float);
  }
  void decode_frame(int f, float* out) const override {
    std::memcpy(out, data_.data() + size_t(f) * floats_, floats_ * sizeof(float));
  }

 private:
  size_t floats_;
  std::vector<float> data_;
};

// Uniform 16-bit quantization in an axis-aligned box: per shot (one box) or per frame (a box a frame).
class Quantized16Codec : public Codec {
 public:
  Quantized16Codec(const Deltas& d, bool per_frame) : floats_(d.frame_floats()) {
    const auto start = std::chrono::steady_clock::now();
    const int boxes = per_frame ? d.frames : 1;
    const size_t floats_per_box = per_frame ? floats_ : d.xyz.size();
    box_.resize(size_t(boxes) * 6);
    q_.resize(d.xyz.size());
    for (int b = 0; b < boxes; ++b) {
      const float* x = d.xyz.data() + size_t(b) * floats_per_box;
      float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      for (size_t i = 0; i < floats_per_box; ++i) {
        lo[i % 3] = std::min(lo[i % 3], x[i]);
        hi[i % 3] = std::max(hi[i % 3], x[i]);
      }
      float* box = box_.data() + size_t(b) * 6;  // lo xyz, step xyz
      for (int c = 0; c < 3; ++c) {
        box[c] = lo[c];
        box[3 + c] = hi[c] > lo[c] ? (hi[c] - lo[c]) / 65535.0f : 1.0f;
      }
      uint16_t* q = q_.data() + size_t(b) * floats_per_box;
      for (size_t i = 0; i < floats_per_box; ++i) {
        const float v = std::round((x[i] - box[i % 3]) / box[3 + i % 3]);
        q[i] = uint16_t(std::clamp(v, 0.0f, 65535.0f));
      }
    }
    per_frame_ = per_frame;
    encode_seconds = seconds_since(start);
    bytes = q_.size() * sizeof(uint16_t) + box_.size() * sizeof(float);
  }
  void decode_frame(int f, float* out) const override {
    const float* box = box_.data() + (per_frame_ ? size_t(f) * 6 : 0);
    const uint16_t* q = q_.data() + size_t(f) * floats_;
    for (size_t i = 0; i < floats_; i += 3) {
      out[i] = box[0] + box[3] * float(q[i]);
      out[i + 1] = box[1] + box[4] * float(q[i + 1]);
      out[i + 2] = box[2] + box[5] * float(q[i + 2]);
    }
  }

 private:
  size_t floats_;
  bool per_frame_ = false;
  std::vector<float> box_;    // boxes x 6: lo xyz (m), step xyz (m)
  std::vector<uint16_t> q_;   // frames x C x 3
};

#ifdef ORIS_BENCH_HAVE_DRACO
// Draco per frame: the frame's C deltas as a point cloud, POSITION quantized so the per-component step
// is <= kGridStepM (bits from the frame's largest extent). Sequential encoding keeps the point order
// (the kd-tree method reorders points, which would lose the vertex mapping).
class DracoCodec : public Codec {
 public:
  explicit DracoCodec(const Deltas& d) : floats_(d.frame_floats()) {
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < d.frames; ++f) {
      const float* x = d.frame(f);
      float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      for (size_t i = 0; i < floats_; ++i) {
        lo[i % 3] = std::min(lo[i % 3], x[i]);
        hi[i % 3] = std::max(hi[i % 3], x[i]);
      }
      const double range = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-9f});
      const int bits = std::clamp(int(std::ceil(std::log2(range / kGridStepM + 1.0))), 1, 30);
      draco::PointCloud cloud;
      cloud.set_num_points(uint32_t(d.count));
      draco::GeometryAttribute position;
      position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
                    sizeof(float) * 3, 0);
      const int id = cloud.AddAttribute(position, true, uint32_t(d.count));
      draco::PointAttribute* attribute = cloud.attribute(id);
      for (int i = 0; i < d.count; ++i) attribute->SetAttributeValue(draco::AttributeValueIndex(i), x + 3 * i);
      draco::Encoder encoder;
      encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
      encoder.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);
      draco::EncoderBuffer buffer;
      const draco::Status status = encoder.EncodePointCloudToBuffer(cloud, &buffer);
      if (!status.ok()) throw std::runtime_error("draco encode: " + status.error_msg_string());
      frames_.emplace_back(buffer.data(), buffer.size());
      bytes += buffer.size();
    }
    encode_seconds = seconds_since(start);
  }
  void decode_frame(int f, float* out) const override {
    draco::DecoderBuffer buffer;
    buffer.Init(frames_[size_t(f)].data(), frames_[size_t(f)].size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
    if (!decoded.ok()) throw std::runtime_error("draco decode failed");
    const std::unique_ptr<draco::PointCloud> cloud = std::move(decoded).value();
    const draco::PointAttribute* attribute = cloud->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    const size_t points = floats_ / 3;
    for (size_t i = 0; i < points; ++i)
      attribute->ConvertValue<float, 3>(attribute->mapped_index(draco::PointIndex(uint32_t(i))), out + 3 * i);
  }

 private:
  size_t floats_;
  std::vector<std::string> frames_;  // one Draco buffer per frame
};
#endif

// ---------------------------------------------------------------------------------------------------
// PCA: a per-shot basis of the centred frames x 3C matrix X, from the eigen-decomposition of the
// frames x frames Gram matrix X X^T (JacobiSVD of 1005 x 28,000 is far too slow).

struct ShotBasis {
  std::vector<float> mean;  // 3C, metres
  Eigen::MatrixXf basis;    // 3C x kMaxRank, orthonormal columns, by decreasing singular value
  double seconds = 0;       // wall time of centring, Gram and eigen-decomposition
  static constexpr int kMaxRank = 128;
};

const ShotBasis& shot_basis(const Deltas& d) {
  static std::map<const Deltas*, ShotBasis> cache;  // one per clip variant
  if (auto it = cache.find(&d); it != cache.end()) return it->second;
  ShotBasis& cached = cache[&d];
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index n = Eigen::Index(d.frame_floats());
  Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> x(d.xyz.data(),
                                                                                          d.frames, n);
  const Eigen::RowVectorXf mean = x.colwise().mean();
  const Eigen::MatrixXf centred = x.rowwise() - mean;  // frames x 3C
  Eigen::MatrixXf gram = Eigen::MatrixXf::Zero(d.frames, d.frames);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(centred);
  const Eigen::MatrixXd gram_d = gram.selfadjointView<Eigen::Lower>().toDenseMatrix().cast<double>();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram_d);  // ascending eigenvalues
  const int rank = std::min<int>(ShotBasis::kMaxRank, d.frames);
  Eigen::MatrixXf u(d.frames, rank);  // left singular vectors scaled by 1 / sigma
  for (int k = 0; k < rank; ++k) {
    const Eigen::Index col = d.frames - 1 - k;
    const double sigma = std::sqrt(std::max(eigen.eigenvalues()(col), 1e-30));
    u.col(k) = (eigen.eigenvectors().col(col) / sigma).cast<float>();
  }
  cached.basis = centred.transpose() * u;  // 3C x rank: right singular vectors
  cached.mean.assign(mean.data(), mean.data() + n);
  cached.seconds = seconds_since(start);
  return cached;
}

void append_varint(std::vector<uint8_t>& out, uint32_t v) {
  while (v >= 0x80) {
    out.push_back(uint8_t(v | 0x80));
    v >>= 7;
  }
  out.push_back(uint8_t(v));
}

uint32_t read_varint(const uint8_t*& p) {
  uint32_t v = 0;
  for (int shift = 0;; shift += 7) {
    const uint8_t b = *p++;
    v |= uint32_t(b & 0x7f) << shift;
    if (!(b & 0x80)) return v;
  }
}

uint32_t zigzag(int32_t v) { return (uint32_t(v) << 1) ^ uint32_t(v >> 31); }
int32_t unzigzag(uint32_t v) { return int32_t(v >> 1) ^ -int32_t(v & 1); }

// PCA rank r: frame ~ mean + sum_k c_fk * basis_k. Basis stored k-major as float32 or as int16 with a
// float scale per column; coefficients float32 (least squares against the stored basis). With
// `residual`, each frame's residual is rounded to the kGridStepM grid and only vertices with a
// non-zero rounded residual are stored: varint count, then per vertex varint(index gap) and one
// byte packing the three values when all are in [-2, 2] ((q0+2)*25 + (q1+2)*5 + q2+2), else 255 and
// three zigzag varints; a uint32 offset a frame.
class PcaCodec : public Codec {
 public:
  // mixed8: columns from the first multiple of 4 past which every column's int8 rounding moves a
  // vertex component by at most kInt8BudgetM (max |coefficient| x half a step) are stored as int8.
  PcaCodec(const Deltas& d, int rank, bool basis16, bool residual, bool mixed8 = false)
      : floats_(d.frame_floats()), rank_(rank), basis16_(basis16), residual_(residual) {
    const ShotBasis& shot = shot_basis(d);
    const auto start = std::chrono::steady_clock::now();
    mean_ = shot.mean;
    const Eigen::MatrixXf v = shot.basis.leftCols(rank);
    const Eigen::Index n = Eigen::Index(floats_);
    Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> x(d.xyz.data(),
                                                                                            d.frames, n);
    Eigen::Map<const Eigen::RowVectorXf> mean(mean_.data(), n);
    Eigen::MatrixXf stored(v.rows(), rank);  // the basis as the decoder sees it
    scale_.assign(size_t(rank), 1.0f);
    int16_columns_ = rank;
    if (basis16 && mixed8) {
      const Eigen::VectorXf max_coeff = ((x.rowwise() - mean) * v).cwiseAbs().colwise().maxCoeff().transpose();
      int last_needing16 = -1;
      for (int k = 0; k < rank; ++k)
        if (max_coeff(k) * v.col(k).cwiseAbs().maxCoeff() / 127.0f * 0.5f > kInt8BudgetM) last_needing16 = k;
      int16_columns_ = std::min(rank, (last_needing16 + 4) / 4 * 4);
      int8_columns = rank - int16_columns_;
    }
    if (basis16) {
      basis16_data_.resize(floats_ * size_t(int16_columns_));
      basis8_data_.resize(floats_ * size_t(rank - int16_columns_));
      for (int k = 0; k < rank; ++k) {
        const bool wide = k < int16_columns_;
        const float scale = std::max(v.col(k).cwiseAbs().maxCoeff(), 1e-30f) / (wide ? 32767.0f : 127.0f);
        scale_[size_t(k)] = scale;
        for (Eigen::Index j = 0; j < v.rows(); ++j) {
          const long q = std::lround(v(j, k) / scale);
          if (wide) {
            basis16_data_[size_t(k) * floats_ + size_t(j)] = int16_t(q);
          } else {
            basis8_data_[size_t(k - int16_columns_) * floats_ + size_t(j)] = int8_t(q);
          }
          stored(j, k) = float(q) * scale;
        }
      }
    } else {
      stored = v;
      basis32_data_.assign(v.data(), v.data() + v.size());  // column-major = k-major
    }
    // Least-squares coefficients against the stored basis: (S^T S) c = S^T (x - mean).
    const Eigen::MatrixXf rhs = stored.transpose() * (x.rowwise() - mean).transpose();  // rank x frames
    const Eigen::MatrixXf normal = stored.transpose() * stored;
    const Eigen::MatrixXf coeffs = normal.ldlt().solve(rhs);
    coeffs_.assign(coeffs.data(), coeffs.data() + coeffs.size());  // column-major: frame-major
    bytes = mean_.size() * 4 + coeffs_.size() * 4 +
            (basis16 ? basis16_data_.size() * 2 + basis8_data_.size() + scale_.size() * 4
                     : basis32_data_.size() * 4);
    if (residual) {
      std::vector<float> recon(floats_);
      for (int f = 0; f < d.frames; ++f) {
        offsets_.push_back(uint32_t(stream_.size()));
        decode_base(f, recon.data());
        const float* target = d.frame(f);
        std::vector<uint8_t> body;
        uint32_t stored_vertices = 0;
        int32_t previous = -1;
        for (int i = 0; i < d.count; ++i) {
          int32_t q[3];
          for (int c = 0; c < 3; ++c)
            q[c] = int32_t(std::lround((double(target[3 * i + c]) - double(recon[3 * i + c])) / kGridStepM));
          if (q[0] == 0 && q[1] == 0 && q[2] == 0) continue;
          append_varint(body, uint32_t(i - previous - 1));
          if (std::abs(q[0]) <= 2 && std::abs(q[1]) <= 2 && std::abs(q[2]) <= 2) {
            body.push_back(uint8_t((q[0] + 2) * 25 + (q[1] + 2) * 5 + (q[2] + 2)));  // 0..124
          } else {
            body.push_back(kEscape);
            for (int c = 0; c < 3; ++c) append_varint(body, zigzag(q[c]));
          }
          previous = i;
          ++stored_vertices;
          ++residual_vertices;
        }
        append_varint(stream_, stored_vertices);
        stream_.insert(stream_.end(), body.begin(), body.end());
      }
      residual_bytes = stream_.size() + offsets_.size() * 4;
      bytes += residual_bytes;
    }
    encode_seconds = shot.seconds + seconds_since(start);
  }

  void decode_frame(int f, float* out) const override {
    decode_base(f, out);
    if (!residual_) return;
    const uint8_t* p = stream_.data() + offsets_[size_t(f)];
    const uint32_t stored_vertices = read_varint(p);
    const float step = float(kGridStepM);
    size_t vertex = 0;
    for (uint32_t s = 0; s < stored_vertices; ++s) {
      vertex += read_varint(p);
      float* o = out + 3 * vertex;
      const uint8_t packed = *p++;
      if (packed != kEscape) {
        o[0] += step * float(packed / 25 - 2);
        o[1] += step * float(packed / 5 % 5 - 2);
        o[2] += step * float(packed % 5 - 2);
      } else {
        o[0] += step * float(unzigzag(read_varint(p)));
        o[1] += step * float(unzigzag(read_varint(p)));
        o[2] += step * float(unzigzag(read_varint(p)));
      }
      ++vertex;
    }
  }

 private:
  // mean + basis * coefficients, in chunks of kChunk floats (the chunk of `out` stays in L1 while every
  // basis column passes over it), four columns at a time (rank is a multiple of 4).
  void decode_base(int f, float* out) const {
    constexpr size_t kChunk = 1024;
    const float* c = coeffs_.data() + size_t(f) * size_t(rank_);
    float w[ShotBasis::kMaxRank];
    for (int k = 0; k < rank_; ++k) w[k] = c[k] * scale_[size_t(k)];
    for (size_t j0 = 0; j0 < floats_; j0 += kChunk) {
      const size_t j1 = std::min(floats_, j0 + kChunk);
      std::memcpy(out + j0, mean_.data() + j0, (j1 - j0) * sizeof(float));
      for (int k = 0; k < rank_; k += 4) {
        if (basis16_ && k < int16_columns_) {
          add_columns(basis16_data_.data(), size_t(k), j0, j1, w + k, out);
        } else if (basis16_) {
          add_columns(basis8_data_.data(), size_t(k - int16_columns_), j0, j1, w + k, out);
        } else {
          add_columns(basis32_data_.data(), size_t(k), j0, j1, w + k, out);
        }
      }
    }
  }
  template <class T>
  void add_columns(const T* basis, size_t k, size_t j0, size_t j1, const float* w, float* out) const {
    const T* b0 = basis + k * floats_;
    const T* b1 = b0 + floats_;
    const T* b2 = b1 + floats_;
    const T* b3 = b2 + floats_;
    for (size_t j = j0; j < j1; ++j)
      out[j] += w[0] * float(b0[j]) + w[1] * float(b1[j]) + w[2] * float(b2[j]) + w[3] * float(b3[j]);
  }

  static constexpr uint8_t kEscape = 255;
  static constexpr float kInt8BudgetM = 1e-5f;  // 0.01 mm

  size_t floats_;
  int rank_;
  bool basis16_, residual_;
  int int16_columns_;                   // basis columns stored as int16 (the rest int8)
  std::vector<float> mean_;             // 3C
  std::vector<int16_t> basis16_data_;   // int16_columns x 3C (k-major)
  std::vector<int8_t> basis8_data_;     // (rank - int16_columns) x 3C (k-major)
  std::vector<float> basis32_data_;     // rank x 3C (k-major)
  std::vector<float> scale_;            // rank: basis value per int16 unit (1 for float32)
  std::vector<float> coeffs_;           // frames x rank
  std::vector<uint8_t> stream_;         // residual stream
  std::vector<uint32_t> offsets_;       // frames: byte offset of each frame's residual
};

// ---------------------------------------------------------------------------------------------------
// Benchmark driver.

struct Measured {
  std::unique_ptr<Codec> codec;
  double max_err_mm = 0, p99_err_mm = 0;
};

using CodecFactory = std::function<std::unique_ptr<Codec>(const Deltas&)>;

const Deltas* deltas_for(const std::string& variant, std::string& error) {
  const char* path = std::getenv("ORIS_CODEC_CLIP");
  if (!path || !*path) {
    error = "set ORIS_CODEC_CLIP to a clip .glb with correctives";
    return nullptr;
  }
  try {
    const Deltas& base = clip_deltas(path);
    if (variant == "ict") return &base;
    static std::map<std::string, Deltas> longs;
    auto it = longs.find(path);
    if (it == longs.end()) it = longs.emplace(path, forward_backward_forward(base)).first;
    return &it->second;
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}

// Encodes once per benchmark name (Google Benchmark calls the function several times) and measures
// the error of every decoded frame against the input.
const Measured& measured(const std::string& name, const Deltas& d, const CodecFactory& factory) {
  static std::string cached_name;
  static Measured cached;
  if (cached_name == name) return cached;
  cached = Measured{};
  cached.codec = factory(d);
  std::vector<float> errors;
  errors.reserve(size_t(d.frames) * size_t(d.count));
  std::vector<float> out(d.frame_floats());
  for (int f = 0; f < d.frames; ++f) {
    cached.codec->decode_frame(f, out.data());
    const float* x = d.frame(f);
    for (size_t i = 0; i < out.size(); i += 3) {
      const double dx = double(out[i]) - x[i], dy = double(out[i + 1]) - x[i + 1], dz = double(out[i + 2]) - x[i + 2];
      errors.push_back(float(std::sqrt(dx * dx + dy * dy + dz * dz) * 1e3));
    }
  }
  const auto p99 = errors.begin() + std::ptrdiff_t(double(errors.size() - 1) * 0.99);
  std::nth_element(errors.begin(), p99, errors.end());
  cached.p99_err_mm = *p99;
  cached.max_err_mm = *std::max_element(p99, errors.end());
  cached_name = name;
  return cached;
}

void run_codec(benchmark::State& state, const std::string& name, const std::string& variant,
               const CodecFactory& factory) {
  std::string error;
  const Deltas* d = deltas_for(variant, error);
  if (!d) {
    state.SkipWithError(error.c_str());
    return;
  }
  const Measured* m = nullptr;
  try {
    m = &measured(name, *d, factory);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  std::vector<float> out(d->frame_floats());
  int frame = 0;
  for (auto _ : state) {
    m->codec->decode_frame(frame, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    if (++frame == d->frames) frame = 0;
  }
  const double raw = double(d->frames) * double(d->count) * 12.0;
  state.counters["bytes_per_frame"] = double(m->codec->bytes) / d->frames;
  state.counters["ratio_to_raw"] = double(m->codec->bytes) / raw;
  state.counters["max_err_mm"] = m->max_err_mm;
  state.counters["p99_err_mm"] = m->p99_err_mm;
  state.counters["encode_ms_per_frame"] = m->codec->encode_seconds * 1e3 / d->frames;
  if (m->codec->residual_bytes) {
    state.counters["residual_bytes_per_frame"] = double(m->codec->residual_bytes) / d->frames;
    state.counters["residual_vertices_per_frame"] = double(m->codec->residual_vertices) / d->frames;
  }
  if (m->codec->int8_columns) state.counters["int8_columns"] = m->codec->int8_columns;
  state.counters["frames"] = d->frames;
  state.counters["vertices"] = d->count;
}

void register_codec(const std::string& option, const CodecFactory& factory) {
  for (const std::string variant : {"ict", "ict_long"}) {
    const std::string name = "BM_Codec_" + option + "/" + variant;
    benchmark::RegisterBenchmark(name.c_str(), [name, variant, factory](benchmark::State& state) {
      run_codec(state, name, variant, factory);
    })->Unit(benchmark::kMicrosecond);
  }
}

const bool kRegistered = [] {
  register_codec("Raw", [](const Deltas& d) { return std::make_unique<RawCodec>(d); });
  register_codec("Quantized16Shot", [](const Deltas& d) { return std::make_unique<Quantized16Codec>(d, false); });
  register_codec("Quantized16Frame", [](const Deltas& d) { return std::make_unique<Quantized16Codec>(d, true); });
#ifdef ORIS_BENCH_HAVE_DRACO
  register_codec("Draco", [](const Deltas& d) { return std::make_unique<DracoCodec>(d); });
#else
  register_codec("Draco", [](const Deltas&) -> std::unique_ptr<Codec> {
    throw std::runtime_error("oris_bench built without Draco (find_package(draco) failed)");
  });
#endif
  for (const int rank : {8, 16, 32, 64}) {
    const std::string r = std::to_string(rank);
    register_codec("PCA" + r, [rank](const Deltas& d) { return std::make_unique<PcaCodec>(d, rank, true, false); });
  }
  register_codec("PCA32F32", [](const Deltas& d) { return std::make_unique<PcaCodec>(d, 32, false, false); });
  for (const int rank : {8, 16, 32, 48, 64, 96, 128}) {
    const std::string r = std::to_string(rank);
    register_codec("PCA" + r + "Residual",
                   [rank](const Deltas& d) { return std::make_unique<PcaCodec>(d, rank, true, true); });
  }
  for (const int rank : {32, 48, 64, 96}) {
    const std::string r = std::to_string(rank);
    register_codec("PCA" + r + "Mixed8Residual",
                   [rank](const Deltas& d) { return std::make_unique<PcaCodec>(d, rank, true, true, true); });
  }
  return true;
}();

}  // namespace

// Model::Impl: hyperparameters, vocabularies, the flat float parameters and
// the inference-only tables derived from them. Internal header.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "network.hpp"
#include "packed_matrix.hpp"
#include "nlbtc/nn.hpp"

namespace nlbtc::nn {

struct Model::Impl {
  Hyperparameters hyper;
  Vocabulary source;
  Vocabulary target;
  std::string metadata;
  detail::FloatBuffer params;

  // Input projections of every vocabulary entry (wx * embedding + bx): with
  // no dropout at inference a token's projection is a lookup, not a GEMV.
  detail::Mat<float> enc_fwd_table, enc_bwd_table, dec_table;
  // The matrices applied at every decoding step, packed for few-vector products.
  // (combine_wc multiplies the encoder states once per utterance.)
  detail::PackedMatrix enc_fwd_wh, enc_bwd_wh, dec_wh, combine_ws, combine_wc, out_w;
  detail::PackedMatrix dec_feed;  // input feeding only
  // Copy only: the gate's weights on the decoder state and context, packed,
  // and its input-embedding term for every target token (1 x target vocabulary).
  detail::PackedMatrix copy_ws, copy_wc;
  detail::Mat<float> copy_embedding_gate;
  // Layers 1.. (index l - 1): recurrent and input weights (the encoder's
  // inputs are the layer below once per utterance, the decoder's a few
  // vectors per step).
  std::vector<detail::PackedMatrix> enc_fwd_up_wh, enc_bwd_up_wh, enc_fwd_up_wx, enc_bwd_up_wx, dec_up_wh, dec_up_wx;
  // An ensemble's other members: the same hyperparameters and vocabularies,
  // their own parameters (their own more_members stay empty). Decoding
  // averages the members' log-probabilities at every step.
  std::vector<Impl> more_members;

  int member_count() const { return 1 + static_cast<int>(more_members.size()); }

  detail::Shapes shapes() const {
    return detail::shapes_of(hyper, source.size(), target.size());
  }
  detail::WeightViews<float> weights() const {
    return detail::bind_views<float, detail::ConstMatMap<float>>(params.data(), shapes());
  }
  // Call after params change.
  void prepare_inference();
};

Model::Impl make_model_impl(Hyperparameters hyper, Vocabulary source, Vocabulary target, detail::FloatBuffer params);

struct ModelAccess {
  static Model make(Model::Impl impl) { return Model(std::make_unique<Model::Impl>(std::move(impl))); }
};

// The file format (model_file.cpp).
std::string serialize_model(const Model::Impl& impl);
Model::Impl deserialize_model(std::string_view bytes, const std::string& name);

}  // namespace nlbtc::nn

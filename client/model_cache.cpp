#include "client/model_cache.hpp"

#include "common/core/sha256.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"

namespace strider::client {

std::shared_ptr<const CachedModel> ModelCache::find(const std::string& hash) const {
  const auto it = models_.find(hash);
  return it == models_.end() ? nullptr : it->second;
}

const Diagnostics* ModelCache::failure(const std::string& hash) const {
  const auto it = failures_.find(hash);
  return it == failures_.end() ? nullptr : &it->second;
}

Result<std::shared_ptr<const CachedModel>> ModelCache::add(const std::string& hash, std::string_view text) {
  using R = Result<std::shared_ptr<const CachedModel>>;
  if (auto found = find(hash)) return found;
  if (const auto f = failures_.find(hash); f != failures_.end()) return R(f->second);
  ++compilations_;
  const std::string source = "model " + hash.substr(0, 12);
  auto entry = std::make_shared<CachedModel>();
  entry->hash = hash;
  Diagnostics errors;
  if (sha256_hex(text) != hash) {
    // The decoder checks this; a second check here keeps the cache honest
    // for any other caller.
    Diagnostic d;
    d.file = source;
    d.message = "the text's SHA-256 is not the hash it was sent under";
    errors.push_back(std::move(d));
  } else if (text.substr(0, kObjectivePrefix.size()) == kObjectivePrefix) {
    auto objective = opt::SyntheticObjective::by_name(text.substr(kObjectivePrefix.size()));
    if (objective.ok()) {
      entry->objective = objective.value();
      entry->name = "objective '" + std::string(objective->name()) + "'";
      entry->gene_count = opt::kSyntheticGeneCount;
    } else {
      errors = objective.errors();
      for (Diagnostic& d : errors)
        if (d.file.empty()) d.file = source;
    }
  } else {
    auto model = load_model_text(text, source);
    if (model.ok()) {
      entry->gene_count = genome::GenomeLayout(model.value()).gene_count();
      entry->name = "model '" + model->name + "'";
      entry->model = std::move(model).value();
      entry->text = std::string(text);
    } else {
      errors = model.errors();
    }
  }
  if (!errors.empty()) {
    failures_[hash] = errors;
    return R(std::move(errors));
  }
  std::shared_ptr<const CachedModel> shared = std::move(entry);
  models_[hash] = shared;
  return shared;
}

}  // namespace strider::client

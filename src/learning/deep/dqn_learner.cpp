#include "yamabico_rl/learning/deep/dqn_learner.h"

#include <dlfcn.h>
#include <torch/nn.h>
#include <torch/optim.h>
#include <torch/utils.h>

#include <cstring>
#include <limits>
#include <stdexcept>

#include "yamabico_rl/learning/state_space.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

void setTorchThreads(int threads) {
  torch::set_num_threads(threads);
  static bool interop_set = false;  // libtorch allows setting it once, before any inter-op work
  if (!interop_set) {
    interop_set = true;
    try {
      at::set_num_interop_threads(threads);
    } catch (const std::exception&) {
    }
  }
  // Debian's libtorch multiplies matrices with OpenBLAS, whose own thread pool ignores the above.
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

namespace {
struct QNet : torch::nn::Module {
  std::vector<torch::nn::Linear> hidden;
  torch::nn::Linear head{nullptr}, value{nullptr};
  bool dueling = false;

  QNet(int inputs, const std::vector<int>& sizes, bool duel) : dueling(duel) {
    int in = inputs;
    for (size_t i = 0; i < sizes.size(); ++i) {
      hidden.push_back(register_module("hidden" + std::to_string(i), torch::nn::Linear(in, sizes[i])));
      in = sizes[i];
    }
    head = register_module("head", torch::nn::Linear(in, kNumActions));
    if (dueling) value = register_module("value", torch::nn::Linear(in, 1));
  }
  torch::Tensor forward(torch::Tensor x) {
    for (auto& l : hidden) x = torch::relu(l(x));
    torch::Tensor q = head(x);
    if (dueling) q = value(x) + q - q.mean(1, true);
    return q;
  }
  std::vector<torch::nn::Linear> layers() {
    std::vector<torch::nn::Linear> all = hidden;
    all.push_back(head);
    if (dueling) all.push_back(value);
    return all;
  }
};

DenseLayer toDense(const torch::nn::Linear& l) {
  DenseLayer d;
  const torch::Tensor w = l->weight.detach().contiguous();
  const torch::Tensor b = l->bias.detach().contiguous();
  d.out = static_cast<int>(w.size(0));
  d.in = static_cast<int>(w.size(1));
  d.w.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
  d.b.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
  return d;
}

void fromDense(torch::nn::Linear& l, const DenseLayer& d) {
  torch::NoGradGuard g;
  if (l->weight.size(0) != d.out || l->weight.size(1) != d.in) throw std::invalid_argument("DqnLearner::setParams: layer shape differs");
  std::memcpy(l->weight.data_ptr<float>(), d.w.data(), d.w.size() * sizeof(float));
  std::memcpy(l->bias.data_ptr<float>(), d.b.data(), d.b.size() * sizeof(float));
}

MlpParams export_(QNet& n) {
  MlpParams p;
  for (auto& l : n.hidden) p.hidden.push_back(toDense(l));
  p.head = toDense(n.head);
  p.dueling = n.dueling;
  if (n.dueling) p.value = toDense(n.value);
  return p;
}
}  // namespace

struct DqnLearner::Impl {
  DqnConfig c;
  int inputs;
  std::shared_ptr<QNet> online, target;
  std::unique_ptr<torch::optim::Adam> opt;
  torch::Tensor mask_add;  // 0 for allowed actions, -inf for the others (1 x actions)
  long long updates = 0;

  void copyTarget() {
    torch::NoGradGuard g;
    auto src = online->parameters();
    auto dst = target->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  void softTarget(double tau) {
    torch::NoGradGuard g;
    auto src = online->parameters();
    auto dst = target->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].mul_(1.0 - tau).add_(src[i], tau);
  }
};

DqnLearner::DqnLearner(const NetworkConfig& net, const DqnConfig& dqn, int inputs, uint64_t seed) : impl_(new Impl) {
  impl_->c = dqn;
  impl_->inputs = inputs;
  torch::manual_seed(seed);
  impl_->online = std::make_shared<QNet>(inputs, net.hiddenSizes(), net.dueling);
  impl_->target = std::make_shared<QNet>(inputs, net.hiddenSizes(), net.dueling);
  impl_->copyTarget();
  impl_->opt = std::make_unique<torch::optim::Adam>(impl_->online->parameters(),
                                                    torch::optim::AdamOptions(dqn.lr).eps(dqn.adam_eps));
  const unsigned mask = dqn.actionMask();
  impl_->mask_add = torch::zeros({1, kNumActions});
  for (int a = 0; a < kNumActions; ++a) {
    if (!(mask & (1u << a))) impl_->mask_add[0][a] = -std::numeric_limits<float>::infinity();
  }
}

DqnLearner::~DqnLearner() = default;

UpdateStats DqnLearner::update(const ReplayBatch& b, std::vector<float>* td_error) {
  Impl& m = *impl_;
  const int64_t n = b.size, d = b.dim;
  auto f32 = [](const std::vector<float>& v, std::vector<int64_t> shape) {
    return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32);
  };
  const torch::Tensor obs = f32(b.obs, {n, d});
  const torch::Tensor next = f32(b.next_obs, {n, d});
  const torch::Tensor ret = f32(b.ret, {n});
  const torch::Tensor disc = f32(b.discount, {n});
  const torch::Tensor weight = f32(b.weight, {n});
  const torch::Tensor act = torch::from_blob(const_cast<int64_t*>(b.action.data()), {n, 1}, torch::kInt64);

  torch::Tensor y;
  {
    torch::NoGradGuard g;
    const torch::Tensor qt = m.target->forward(next);
    torch::Tensor pick;
    if (m.c.double_q) {
      pick = (m.online->forward(next) + m.mask_add).argmax(1, true);
    } else {
      pick = (qt + m.mask_add).argmax(1, true);
    }
    y = ret + disc * qt.gather(1, pick).squeeze(1);
  }
  const torch::Tensor q = m.online->forward(obs).gather(1, act).squeeze(1);
  const torch::Tensor td = q - y;
  torch::Tensor per;
  if (m.c.huber) {
    const torch::Tensor a = td.abs();
    const torch::Tensor quad = a.clamp_max(m.c.huber_delta);
    per = 0.5 * quad * quad + m.c.huber_delta * (a - quad);
  } else {
    per = 0.5 * td * td;
  }
  const torch::Tensor loss = (per * weight).mean();
  m.opt->zero_grad();
  loss.backward();
  if (m.c.grad_clip > 0) torch::nn::utils::clip_grad_norm_(m.online->parameters(), m.c.grad_clip);
  m.opt->step();
  ++m.updates;
  if (m.c.target_update > 0) {
    if (m.updates % m.c.target_update == 0) m.copyTarget();
  } else {
    m.softTarget(m.c.tau);
  }
  UpdateStats s;
  s.loss = loss.item<double>();
  s.mean_q = q.detach().mean().item<double>();
  if (td_error) {
    const torch::Tensor t = td.detach().contiguous();
    td_error->assign(t.data_ptr<float>(), t.data_ptr<float>() + n);
  }
  return s;
}

long long DqnLearner::updates() const { return impl_->updates; }

MlpParams DqnLearner::params() const { return export_(*impl_->online); }
MlpParams DqnLearner::targetParams() const { return export_(*impl_->target); }

void DqnLearner::setParams(const MlpParams& p) {
  auto layers = impl_->online->layers();
  std::vector<const DenseLayer*> src;
  for (const DenseLayer& l : p.hidden) src.push_back(&l);
  src.push_back(&p.head);
  if (p.dueling) src.push_back(&p.value);
  if (src.size() != layers.size() || p.dueling != impl_->online->dueling) {
    throw std::invalid_argument("DqnLearner::setParams: another network shape");
  }
  for (size_t i = 0; i < layers.size(); ++i) fromDense(layers[i], *src[i]);
  impl_->copyTarget();
}

std::vector<float> DqnLearner::values(const std::vector<float>& obs, int n) const {
  torch::NoGradGuard g;
  const torch::Tensor x = torch::from_blob(const_cast<float*>(obs.data()), {n, impl_->inputs}, torch::kFloat32);
  const torch::Tensor q = impl_->online->forward(x).contiguous();
  return std::vector<float>(q.data_ptr<float>(), q.data_ptr<float>() + q.numel());
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl

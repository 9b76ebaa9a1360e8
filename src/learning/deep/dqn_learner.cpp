#include "yamabico_rl/learning/deep/dqn_learner.h"

#include <dlfcn.h>
#include <torch/nn.h>
#include <torch/optim.h>
#include <torch/utils.h>

#include <condition_variable>
#include <cstring>
#include <functional>
#include <mutex>
#include <thread>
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

/** One thread that runs a job handed to it, and waits to be handed the next. */
class Helper {
 public:
  Helper() : thread_([this] { loop(); }) {}
  ~Helper() {
    {
      std::lock_guard<std::mutex> l(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void run(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> l(m_);
      job_ = std::move(job);
      busy_ = true;
      error_ = nullptr;
    }
    cv_.notify_all();
  }
  void wait() {
    std::unique_lock<std::mutex> l(m_);
    done_.wait(l, [this] { return !busy_; });
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void loop() {
    setTorchThreads(1);
    while (true) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [this] { return quit_ || (busy_ && job_); });
        if (quit_) return;
        job = std::move(job_);
        job_ = nullptr;
      }
      std::exception_ptr err;
      try {
        job();
      } catch (...) {
        err = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> l(m_);
        busy_ = false;
        error_ = err;
      }
      done_.notify_all();
    }
  }
  std::mutex m_;
  std::condition_variable cv_, done_;
  std::function<void()> job_;
  bool busy_ = false, quit_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

struct DqnLearner::Impl {
  DqnConfig c;
  int inputs;
  std::shared_ptr<QNet> online, target;
  std::unique_ptr<torch::optim::Adam> opt;
  torch::Tensor mask_add;  // 0 for allowed actions, -inf for the others (1 x actions)
  long long updates = 0;
  // with two threads: replicas of both networks for the batch's second half, and their thread
  std::shared_ptr<QNet> online2, target2;
  std::unique_ptr<Helper> helper;
  long long target_version = 0, replica_target_version = -1;

  void syncReplica() {
    torch::NoGradGuard g;
    auto src = online->parameters();
    auto dst = online2->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
    if (replica_target_version != target_version) {
      auto ts = target->parameters();
      auto td = target2->parameters();
      for (size_t i = 0; i < ts.size(); ++i) td[i].copy_(ts[i]);
      replica_target_version = target_version;
    }
  }

  void copyTarget() {
    torch::NoGradGuard g;
    auto src = online->parameters();
    auto dst = target->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
    ++target_version;
  }
  void softTarget(double tau) {
    torch::NoGradGuard g;
    auto src = online->parameters();
    auto dst = target->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].mul_(1.0 - tau).add_(src[i], tau);
    ++target_version;
  }
};

DqnLearner::DqnLearner(const NetworkConfig& net, const DqnConfig& dqn, int inputs, uint64_t seed, int threads)
    : impl_(new Impl) {
  impl_->c = dqn;
  impl_->inputs = inputs;
  torch::manual_seed(seed);
  impl_->online = std::make_shared<QNet>(inputs, net.hiddenSizes(), net.dueling);
  impl_->target = std::make_shared<QNet>(inputs, net.hiddenSizes(), net.dueling);
  impl_->copyTarget();
  if (threads > 1) {
    impl_->online2 = std::make_shared<QNet>(inputs, net.hiddenSizes(), net.dueling);
    impl_->target2 = std::make_shared<QNet>(inputs, net.hiddenSizes(), net.dueling);
    impl_->helper = std::make_unique<Helper>();
  }
  impl_->opt = std::make_unique<torch::optim::Adam>(impl_->online->parameters(),
                                                    torch::optim::AdamOptions(dqn.lr).eps(dqn.adam_eps));
  const unsigned mask = dqn.actionMask();
  impl_->mask_add = torch::zeros({1, kNumActions});
  for (int a = 0; a < kNumActions; ++a) {
    if (!(mask & (1u << a))) impl_->mask_add[0][a] = -std::numeric_limits<float>::infinity();
  }
}

DqnLearner::~DqnLearner() = default;

namespace {
/** The loss of rows [r0, r1) of a batch of n, summed and divided by n (so that the halves add up to the
 *  batch's mean), back-propagated into `online`'s gradients; the rows' TD errors go to td[r0..r1). */
struct HalfResult {
  double loss = 0.0, q_sum = 0.0;
};
HalfResult halfLoss(QNet& online, QNet& target, const DqnConfig& c, const torch::Tensor& mask_add,
                    const ReplayBatch& b, int64_t r0, int64_t r1, float* td_out) {
  const int64_t n = r1 - r0, d = b.dim;
  auto f32 = [&](const std::vector<float>& v, int64_t width) {
    return torch::from_blob(const_cast<float*>(v.data()) + r0 * width, {n, width}, torch::kFloat32);
  };
  const torch::Tensor obs = f32(b.obs, d);
  const torch::Tensor next = f32(b.next_obs, d);
  const torch::Tensor ret = f32(b.ret, 1).squeeze(1);
  const torch::Tensor disc = f32(b.discount, 1).squeeze(1);
  const torch::Tensor weight = f32(b.weight, 1).squeeze(1);
  const torch::Tensor act = torch::from_blob(const_cast<int64_t*>(b.action.data()) + r0, {n, 1}, torch::kInt64);
  torch::Tensor y;
  {
    torch::NoGradGuard g;
    const torch::Tensor qt = target.forward(next);
    const torch::Tensor pick = ((c.double_q ? online.forward(next) : qt) + mask_add).argmax(1, true);
    y = ret + disc * qt.gather(1, pick).squeeze(1);
  }
  const torch::Tensor q = online.forward(obs).gather(1, act).squeeze(1);
  const torch::Tensor td = q - y;
  torch::Tensor per;
  if (c.huber) {
    const torch::Tensor a = td.abs();
    const torch::Tensor quad = a.clamp_max(c.huber_delta);
    per = 0.5 * quad * quad + c.huber_delta * (a - quad);
  } else {
    per = 0.5 * td * td;
  }
  const torch::Tensor loss = (per * weight).sum() / static_cast<double>(b.size);
  loss.backward();
  HalfResult r;
  r.loss = loss.item<double>();
  r.q_sum = q.detach().sum().item<double>();
  if (td_out) {
    const torch::Tensor t = td.detach().contiguous();
    std::memcpy(td_out, t.data_ptr<float>(), static_cast<size_t>(n) * sizeof(float));
  }
  return r;
}

void zeroGrads(QNet& n) {
  for (auto& p : n.parameters()) {
    if (p.grad().defined()) p.grad().zero_();
  }
}
}  // namespace

UpdateStats DqnLearner::update(const ReplayBatch& b, std::vector<float>* td_error) {
  Impl& m = *impl_;
  const int64_t n = b.size;
  if (td_error) td_error->resize(static_cast<size_t>(n));
  float* td = td_error ? td_error->data() : nullptr;
  HalfResult r, r2;
  zeroGrads(*m.online);
  if (m.helper && n >= 2) {
    // the second half of the batch on a replica, on the helper thread
    const int64_t h = n / 2;
    m.syncReplica();
    zeroGrads(*m.online2);
    m.helper->run([&] { r2 = halfLoss(*m.online2, *m.target2, m.c, m.mask_add, b, h, n, td ? td + h : nullptr); });
    r = halfLoss(*m.online, *m.target, m.c, m.mask_add, b, 0, h, td);
    m.helper->wait();
    torch::NoGradGuard g;
    auto mine = m.online->parameters();
    auto theirs = m.online2->parameters();
    for (size_t i = 0; i < mine.size(); ++i) mine[i].mutable_grad().add_(theirs[i].grad());
  } else {
    r = halfLoss(*m.online, *m.target, m.c, m.mask_add, b, 0, n, td);
  }
  if (m.c.grad_clip > 0) torch::nn::utils::clip_grad_norm_(m.online->parameters(), m.c.grad_clip);
  m.opt->step();
  ++m.updates;
  if (m.c.target_update > 0) {
    if (m.updates % m.c.target_update == 0) m.copyTarget();
  } else {
    m.softTarget(m.c.tau);
  }
  UpdateStats s;
  s.loss = r.loss + r2.loss;
  s.mean_q = (r.q_sum + r2.q_sum) / static_cast<double>(n);
  return s;
}

long long DqnLearner::updates() const { return impl_->updates; }

void DqnLearner::setLearningRate(double lr) {
  for (auto& g : impl_->opt->param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
}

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

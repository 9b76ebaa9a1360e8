#pragma once
/**
 * @file deep_config.h
 * @brief The configuration of the deep Q-learner: what it observes (ObservationConfig), its network
 * (NetworkConfig), the DQN-family update (DqnConfig) and the training run (DeepTrainConfig), each with
 * a visit() as every config of the package; config/deep.yaml documents every key.
 */
#include <cstdint>
#include <string>
#include <vector>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief What one observation holds (the encoder's layout follows from it and the sensors). */
struct ObservationConfig {
  bool sonar = true;            //!< the 7 front sonar ranges as read (max range: no echo)
  bool target = true;           //!< the tracker's continuous measures (visible, centre, box, area, size, lost side)
  bool actions = true;          //!< per frame, the action that led to it (one-hot)
  bool memory = true;           //!< where the target was last seen (centre x, size) and how long ago
  bool elapsed = false;         //!< the episode's elapsed time, as a share of the time limit
  std::string history = "1,2,4,8";//!< lags [decisions] of the earlier frames stacked beside the current one ("": none)
  bool image = false;           //!< a downsampled colour camera image (current frame only)
  int image_width = 16;         //!< [px] of the downsampled image
  int image_height = 12;        //!< [px]
  double memory_horizon = 60.0; //!< [decisions] "how long ago" saturates at 1 after this many

  template <class V>
  void visit(V& v) {
    v("sonar", sonar, 0, 1, "the 7 front sonar ranges, as read");
    v("target", target, 0, 1, "the tracker's continuous measures");
    v("actions", actions, 0, 1, "per frame, the action that led to it (one-hot)");
    v("memory", memory, 0, 1, "where the target was last seen and how long ago");
    v("elapsed", elapsed, 0, 1, "elapsed episode time as a share of the time limit");
    v("history", history, 0, 0, "lags [decisions] of the stacked earlier frames, comma-separated ('' none)");
    v("image", image, 0, 1, "a downsampled colour camera image");
    v("image_width", image_width, 1, 160, "[px] downsampled image width");
    v("image_height", image_height, 1, 120, "[px] downsampled image height");
    v("memory_horizon", memory_horizon, 1.0, 100000.0, "[decisions] horizon of the 'last seen' age");
  }
  /** @brief The history lags, ascending and distinct; throws ParamError for a malformed list. */
  std::vector<int> historyLags() const;
  void check() const;
};

/** @brief The Q network: a multilayer perceptron over the encoded observation. */
struct NetworkConfig {
  std::string hidden = "128,128";  //!< hidden layer widths, comma-separated
  bool dueling = false;            //!< value and advantage streams (Wang et al. 2016)

  template <class V>
  void visit(V& v) {
    v("hidden", hidden, 0, 0, "hidden layer widths, comma-separated");
    v("dueling", dueling, 0, 1, "dueling value/advantage head");
  }
  std::vector<int> hiddenSizes() const;
  void check() const;
};

/** @brief The update rule: DQN with its usual parts, each switchable. */
struct DqnConfig {
  double gamma = 0.99;             //!< discount per control period (a decision of k periods: gamma^k)
  int n_step = 20;                 //!< multi-step returns over n decisions (1: one-step)
  bool double_q = true;            //!< double Q-learning: the online net picks, the target net values
  int target_update = 2000;        //!< gradient steps between hard target-net copies (0: soft, tau)
  double tau = 0.005;              //!< soft target update rate when target_update is 0
  bool huber = true;               //!< Huber loss (false: squared error)
  double huber_delta = 1.0;        //!< Huber threshold
  double lr = 5e-4;                //!< Adam learning rate
  double lr_end = 0.0001;          //!< < 0: lr throughout; else the rate falls linearly to it over the run's decisions
  double adam_eps = 1e-4;          //!< Adam epsilon
  double grad_clip = 10.0;         //!< max gradient norm (0: no clipping)
  int batch = 128;                 //!< transitions per gradient step
  long long replay_capacity = 200000; //!< transitions kept
  long long learning_starts = 5000;//!< decisions collected before the first gradient step
  double train_every = 32.0;       //!< decisions collected per gradient step
  bool prioritized = false;        //!< prioritised replay (Schaul et al. 2016)
  double per_alpha = 0.6;          //!< priority exponent
  double per_beta = 0.4;           //!< importance-sampling exponent at the start (annealed to 1)
  double per_eps = 1e-3;           //!< added to |TD error|
  std::string exploration = "epsilon"; //!< epsilon (epsilon-greedy) or boltzmann
  double eps_start = 1.0;          //!< epsilon (or temperature) at the start
  double eps_end = 0.02;           //!< at the end of the decay
  long long eps_decay = 150000;    //!< decisions over which it decays linearly
  int action_repeat = 1;           //!< control periods one decision lasts
  bool reverse_actions = false;    //!< false: Bw/Bw, Bw/St, St/Bw are never chosen (LearnConfig's option)
  bool timeout_terminal = true;    //!< a timeout ends in a state of value 0 (LearnConfig's option)

  template <class V>
  void visit(V& v) {
    v("gamma", gamma, 0.0, 1.0, "discount per control period");
    v("n_step", n_step, 1, 1000, "multi-step return length [decisions]");
    v("double_q", double_q, 0, 1, "double Q-learning");
    v("target_update", target_update, 0, 100000000, "gradient steps between target-net copies (0: soft)");
    v("tau", tau, 0.0, 1.0, "soft target update rate (target_update 0)");
    v("huber", huber, 0, 1, "Huber loss (false: squared error)");
    v("huber_delta", huber_delta, 1e-6, 1e6, "Huber threshold");
    v("lr", lr, 1e-8, 1.0, "Adam learning rate");
    v("lr_end", lr_end, -1.0, 1.0, "<0: constant lr; else lr falls linearly to this over max_decisions");
    v("adam_eps", adam_eps, 1e-12, 1.0, "Adam epsilon");
    v("grad_clip", grad_clip, 0.0, 1e6, "max gradient norm (0: none)");
    v("batch", batch, 1, 65536, "transitions per gradient step");
    v("replay_capacity", replay_capacity, 100, 1e9, "transitions kept in the replay memory");
    v("learning_starts", learning_starts, 0, 1e12, "decisions before the first gradient step");
    v("train_every", train_every, 0.01, 1e6, "decisions collected per gradient step");
    v("prioritized", prioritized, 0, 1, "prioritised replay");
    v("per_alpha", per_alpha, 0.0, 10.0, "priority exponent");
    v("per_beta", per_beta, 0.0, 1.0, "importance-sampling exponent at the start");
    v("per_eps", per_eps, 0.0, 1e3, "added to |TD error| in priorities");
    v("exploration", exploration, 0, 0, "epsilon or boltzmann");
    v("eps_start", eps_start, 0.0, 1e6, "epsilon (or temperature) at the start");
    v("eps_end", eps_end, 0.0, 1e6, "epsilon (or temperature) after the decay");
    v("eps_decay", eps_decay, 0, 1e12, "decisions of the linear decay");
    v("action_repeat", action_repeat, 1, 1000, "control periods per decision");
    v("reverse_actions", reverse_actions, 0, 1, "false: the three reversing actions are never chosen");
    v("timeout_terminal", timeout_terminal, 0, 1, "a timeout ends in a state of value 0");
  }
  /** @brief Allowed actions as a bit mask (learning::LearnConfig::actionMask()). */
  unsigned actionMask() const;
  /** @brief Discount of one decision: gamma^action_repeat. */
  double decisionGamma() const;
  void check() const;
};

/** @brief One training run. */
struct DeepTrainConfig {
  int seed = 1;                      //!< seeds the network, the scenarios, exploration and replay
  int envs = 8;                      //!< simulated robots collecting in lockstep (the result depends on it)
  int threads = 1;                   //!< threads stepping them beside the learner's (the result does not depend on it)
  int learner_threads = 1;           //!< threads of a gradient step (2: the batch in halves; see DqnLearner)
  int round_decisions = 16;          //!< decisions per environment between two parameter hand-overs
  long long max_decisions = 1600000; //!< stop after this many decisions (all environments)
  double max_seconds = 1800.0;       //!< [s] wall-time limit (a safety net; stop by decisions for reproducibility)
  int window = 100;                  //!< episodes in the moving success window
  double between_share = -1.0;       //!< share of training scenarios with the obstacle in the way (< 0: the simulator's)
  double progress_interval = 2.0;    //!< [s] between progress lines
  long long check_every = 100000;    //!< decisions between greedy checks of the network (0: none; the last network is kept)
  long long check_from = 600000;     //!< decisions before the first check
  int check_episodes = 500;          //!< scenarios of a check (their own random stream, not an evaluation set)
  double check_between_share = 0.7;  //!< their share with the obstacle in the way (< 0: as training)

  template <class V>
  void visit(V& v) {
    v("seed", seed, 0, 2147483647, "random seed of the run");
    v("envs", envs, 1, 1024, "environments collecting in lockstep");
    v("threads", threads, 0, 64, "collector threads beside the learner (0: the learner's thread collects too)");
    v("learner_threads", learner_threads, 1, 2, "threads of a gradient step (2: the batch split in halves)");
    v("round_decisions", round_decisions, 1, 100000, "decisions per environment per round");
    v("max_decisions", max_decisions, 1, 1e13, "decision limit of the run");
    v("max_seconds", max_seconds, 0.1, 1e7, "[s] wall-time limit");
    v("window", window, 1, 1000000, "episodes in the success window");
    v("between_share", between_share, -1.0, 1.0, "training share of obstacle-in-the-way scenarios (<0: sim's)");
    v("progress_interval", progress_interval, 0.0, 1e6, "[s] between progress lines");
    v("check_every", check_every, 0, 1e13, "decisions between greedy checks (0: none, keep the last network)");
    v("check_from", check_from, 0, 1e13, "decisions before the first check");
    v("check_episodes", check_episodes, 1, 1000000, "scenarios per greedy check");
    v("check_between_share", check_between_share, -1.0, 1.0, "their obstacle-in-the-way share (<0: training's)");
  }
};

/** @brief Everything the deep learner is configured with (config/deep.yaml). */
struct DeepConfig {
  ObservationConfig observation;
  NetworkConfig network;
  DqnConfig dqn;
  DeepTrainConfig train;

  template <class V>
  void visit(V& v) {
    PrefixedVisitor<V> o(v, "observation/");
    observation.visit(o);
    PrefixedVisitor<V> n(v, "network/");
    network.visit(n);
    PrefixedVisitor<V> d(v, "dqn/");
    dqn.visit(d);
    PrefixedVisitor<V> t(v, "train/");
    train.visit(t);
  }
  /** @brief Ranges and names; throws ParamError naming the key. */
  void check();
};

/** @brief A comma-separated list of positive integers ("256,256"); throws ParamError naming `key`. */
std::vector<int> parseIntList(const std::string& text, const std::string& key, bool allow_empty);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl

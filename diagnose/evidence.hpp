// The penalised likelihood of `lever diagnose`'s first gate: BIC over the weighted residuals,
// channel by channel with its own variance, on an effective sample size that discounts
// autocorrelation (a slow residual of 10,000 samples carries far fewer independent ones).
#pragma once
#include <string>
#include <vector>

#include "diagnose/recording_set.hpp"

namespace lever::diagnose {

// n / tau, tau = 1 + 2 sum rho_k the integrated autocorrelation time of the series about its
// mean (trapezoids over lags 1, 2, 4, ... while rho > 0.02); in [1, n].
double effective_samples(const std::vector<double>& series);

// Effective samples per channel of `residuals`: summed over its recordings' stretches.
std::vector<double> effective_samples_by_channel(const Residuals& residuals);

// The channels an effect moves: those whose weighted squared residual changes from `before` to
// `after` by more than kMovedChannel of all channels' together. Of all, not of its own: a channel
// fitted down to its noise moves by a percent of itself under the solver's scatter.
constexpr double kMovedChannel = 0.01;
std::vector<std::string> moved_channels(const Residuals& before, const Residuals& after);

// `residuals` kept to the named channels (renumbered in their order of first appearance).
Residuals only_channels(const Residuals& residuals, const std::vector<std::string>& channels);

// BIC(after) - BIC(before) for `extra_parameters` more free parameters, on the pooled weighted
// residual: N ln(RSS_after/RSS_before) + extra_parameters ln N. N is the channels times the
// median of their effective samples in `before` (the reference every candidate is compared
// with): the median, because a channel the model already fits to its white noise would
// otherwise count its every sample as evidence for or against an effect that barely touches it.
// `moved_only` (a shaft as recorded, where the drive line's effects reach the torque and the
// accelerometer alone and the pack's effects the pack's channels alone): over the channels the
// effect moves, if any, channel by channel (delta_bic_by_channel), so that channels it cannot
// change do not dilute its evidence, and an effect seen in four channels is not judged on a
// weaker footing than one seen in one: pooled, the four slow pack channels' median set N for a
// load, while a current sensor's offset had the current's own, ten times larger.
double delta_bic(const Residuals& before, const Residuals& after, int extra_parameters, bool moved_only = false);

// Sum over channels of n_c ln(RSS_after_c / RSS_before_c), n_c the channel's own effective samples
// in `before`, plus extra_parameters ln(sum n_c): each channel's evidence on its own variance and
// its own independent samples.
double delta_bic_by_channel(const Residuals& before, const Residuals& after, int extra_parameters);

}  // namespace lever::diagnose

# The benchmark protocol of a trained PPS-Insert-v0 policy: the targets `pps-eval` checks it against when the
# reference policy is evaluated beside it on the same episodes (`pps-eval POLICY stiff switch ... --targets
# configs/benchmark_insert.yaml`; this file is the default). A reported figure is measured on a block of seeds
# that no development looked at.
env_id: PPS-Insert-v0
reference: stiff          # the scripted policy whose mean peak contact force the force ratio divides by
min_success: 0.97         # success rate at least this, and at least the best evaluated scripted policy's
max_force_ratio: 0.5      # mean peak contact force at most this fraction of the reference's, and at most the
                          # best evaluated scripted policy's
min_delta_free: 40.0      # deg: mean shape delta in free space at least this (it positions stiffly)
max_delta_contact: 15.0   # deg: mean shape delta in contact at most this (it inserts compliantly)
max_env_steps: 2000000    # env steps of training in all: demonstrations and the stages or policy it started from

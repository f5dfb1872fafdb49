task: door
robot: ur5e
steps: 46000
eval_episodes: 5
eval_mean_return: 307.3750881
eval_std_return: 46.15727258
eval_success_rate: 0

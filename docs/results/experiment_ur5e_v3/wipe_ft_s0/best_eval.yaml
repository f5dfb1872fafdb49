task: wipe
robot: ur5e
steps: 100000
eval_episodes: 5
eval_mean_return: 87.85314683
eval_std_return: 24.30467299
eval_success_rate: 0

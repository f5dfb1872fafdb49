task: wipe
robot: ur5e
steps: 60000
eval_episodes: 5
eval_mean_return: 124.0539712
eval_std_return: 22.69433192
eval_success_rate: 0

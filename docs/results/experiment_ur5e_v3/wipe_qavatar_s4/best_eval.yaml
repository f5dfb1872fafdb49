task: wipe
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 153.2650721
eval_std_return: 49.77964942
eval_success_rate: 0.2

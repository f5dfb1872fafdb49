task: wipe
robot: ur5e
steps: 90000
eval_episodes: 5
eval_mean_return: 113.1968787
eval_std_return: 46.21069003
eval_success_rate: 0

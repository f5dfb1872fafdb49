task: wipe
robot: ur5e
steps: 70000
eval_episodes: 5
eval_mean_return: 112.5906828
eval_std_return: 41.76142974
eval_success_rate: 0

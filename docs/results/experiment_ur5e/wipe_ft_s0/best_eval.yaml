task: wipe
robot: ur5e
steps: 98000
eval_episodes: 5
eval_mean_return: 81.77498408
eval_std_return: 35.47382251
eval_success_rate: 0

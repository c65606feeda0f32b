description: >
  A battery losing 1 % of its voltage per second (a deliberately fast drain, so that a few
  seconds of flight show it): at a fixed throttle the thrust falls 2 % per second at first.
battery:
  drain_rate: 0.01   # 1/s

// Empty: the probe fails at configure time.

def globe(*a, **k):
    raise NotImplementedError

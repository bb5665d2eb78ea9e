"""What the wheel's Python tests share."""


def raises(kind, call, *words):
    """Calls `call`, which must raise `kind` with every one of `words` in its message."""
    try:
        call()
    except kind as e:
        for word in words:
            assert word in str(e), (word, str(e))
        return e
    raise AssertionError(f"no {kind.__name__}")

"""meshcat 0.3.2 imports a pyzmq module that warns on import; the warning says nothing about
symoro (tell pyproject's filterwarnings the same if it should apply everywhere)."""


def pytest_configure(config):
    config.addinivalue_line("filterwarnings",
                            "ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")

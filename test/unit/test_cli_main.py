"""The ``ship-sim`` parser: subcommand modules load only when named; bench finds its suites."""
import argparse
import ast
import subprocess
import sys
import textwrap

import pytest

from ship_sim.cli import bench, main as cli
from ship_sim.config import Config
from ship_sim.errors import ShipSimError


def _loaded_cli_modules(argv):
    code = textwrap.dedent(f'''
        import contextlib, io, sys
        from ship_sim.cli import main
        with contextlib.redirect_stdout(io.StringIO()):
            try:
                main.main({argv!r})
            except SystemExit:
                pass
        print(sorted(m for m in sys.modules if m.startswith('ship_sim.cli.')))
        ''')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    return ast.literal_eval(result.stdout.strip())


def test_top_level_help_imports_no_subcommand_module():
    assert _loaded_cli_modules(['--help']) == ['ship_sim.cli.main']


def test_a_subcommand_imports_only_its_module():
    assert _loaded_cli_modules(['ocean', '--help']) == ['ship_sim.cli.main',
                                                        'ship_sim.cli.ocean']


def test_build_parser_without_arguments_has_every_subcommands_options():
    parser = cli.build_parser()
    assert parser.parse_args(['run', '--out', 'x', '--frames', '3']).frames == 3
    assert parser.parse_args(['thesis', '--out', 'x', '--jobs', '1']).jobs == 1
    assert parser.parse_args(['bench', '--suite', 'ocean']).suite == ['ocean']
    assert parser.parse_args(['export', 'dir', '--format', 'csv']).format == 'csv'
    assert set(parser._subparsers._group_actions[0].choices) == set(cli.COMMANDS)


def test_a_partial_parser_lists_every_subcommand():
    parser = cli.build_parser(['ocean'])
    assert parser.parse_args(['ocean', '--json']).json
    with pytest.raises(SystemExit):   # run's options were not added
        parser.parse_args(['run', '--out', 'x'])
    assert all(name in parser.format_help() for name in cli.COMMANDS)


# --- bench suites ---------------------------------------------------------------------------

def test_bench_finds_the_ros_free_suites():
    suites = bench.available_suites()
    assert suites['ocean'] == 'ship_sim.benchmarks.ocean'
    assert suites['dynamics'] == 'ship_sim.benchmarks.dynamics'


@pytest.fixture
def fake_ros_suites(tmp_path, monkeypatch):
    """A package ``fake_ros_bench`` with suites ping and pong, in place of the ROS one."""
    package = tmp_path / 'fake_ros_bench'
    package.mkdir()
    (package / '__init__.py').write_text('')
    for name in ('ping', 'pong'):
        (package / f'{name}.py').write_text(f'def run(config, args):\n    print("{name} ran")\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(bench, 'SUITE_PACKAGES', ('ship_sim.benchmarks', 'fake_ros_bench'))
    monkeypatch.setattr(bench, 'ROS_PACKAGE', 'fake_ros_bench')
    return monkeypatch


def test_bench_adds_the_ros_suites_where_rclpy_is_installed(fake_ros_suites, capsys):
    fake_ros_suites.setattr(bench, '_rclpy_installed', lambda: True)
    suites = bench.available_suites()
    assert suites['ping'] == 'fake_ros_bench.ping' and 'ocean' in suites
    args = argparse.Namespace(suite=['ping,pong'], quick=True)
    assert bench.run(args, Config()) == 0
    assert capsys.readouterr().out.splitlines() == ['== ping ==', 'ping ran', '== pong ==',
                                                    'pong ran']
    bench.run(argparse.Namespace(suite=['pong', 'ping'], quick=True), Config())
    assert capsys.readouterr().out.splitlines()[::2] == ['== pong ==', '== ping ==']


def test_bench_leaves_the_ros_suites_out_quietly_without_rclpy(fake_ros_suites):
    fake_ros_suites.setattr(bench, '_rclpy_installed', lambda: False)
    suites = bench.available_suites()
    assert 'ping' not in suites and 'ocean' in suites
    with pytest.raises(ShipSimError, match='--suite ping starts ROS 2 nodes and needs rclpy'):
        bench.run(argparse.Namespace(suite=['ping'], quick=True), Config())
    with pytest.raises(ShipSimError, match='--suite expects one of .*got nope'):
        bench.run(argparse.Namespace(suite=['nope'], quick=True), Config())


def test_bench_leaves_a_missing_ros_package_out_quietly(monkeypatch):
    monkeypatch.setattr(bench, 'SUITE_PACKAGES', ('ship_sim.benchmarks',
                                                  'ship_sim.ros.no_such_benchmarks'))
    monkeypatch.setattr(bench, 'ROS_PACKAGE', 'ship_sim.ros.no_such_benchmarks')
    monkeypatch.setattr(bench, '_rclpy_installed', lambda: True)
    assert 'ocean' in bench.available_suites()


def test_bench_help_is_the_same_with_and_without_rclpy(monkeypatch):
    # docs/cli.md is generated from the help: it must not depend on the machine.
    def help_text() -> str:
        parser = argparse.ArgumentParser()
        bench.add_arguments(parser)
        return parser.format_help()
    monkeypatch.setattr(bench, '_rclpy_installed', lambda: True)
    with_ros = help_text()
    monkeypatch.setattr(bench, '_rclpy_installed', lambda: False)
    assert help_text() == with_ros
    assert 'node' in with_ros and 'ocean' in with_ros

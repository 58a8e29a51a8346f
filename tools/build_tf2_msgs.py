"""Generate and build the ``tf2_msgs`` message package into a venv that has no wheel for it.

The ``ros-jazzy-*`` wheels bring rclpy, ``geometry_msgs`` and the rosidl code generators
(``rosidl_adapter``, ``rosidl_generator_c``/``_py``/``_type_description`` and the
``rosidl_typesupport_c``/``_introspection_c``/``_fastrtps_c`` type supports) but no
``tf2_msgs``, so a node in such a venv cannot publish ``/tf``.  ``tf2_msgs/msg/TFMessage`` is
one line, ``geometry_msgs/TransformStamped[] transforms``; this script runs the same chain a
colcon build of the package runs (``rosidl_generate_interfaces``), without CMake or ament:

1. ``.msg`` -> ``.idl`` (``rosidl_adapter``), the type-description hash (RIHS01, what DDS
   discovery compares between a publisher and a subscriber),
2. the C structs, the C type-support dispatch, the introspection and Fast-CDR type supports
   and the Python module with its C converters (the ``rosidl_cli`` generator extensions),
3. one ``gcc``/``g++`` call per library, linked against the venv's ``geometry_msgs``,
   ``std_msgs`` and ``builtin_interfaces`` libraries,
4. installed where the wheels put theirs: ``<venv>/lib`` (on the ``LD_LIBRARY_PATH`` that the
   wheels' bootstrapper sets), ``site-packages/tf2_msgs``, ``<venv>/share/tf2_msgs`` and the
   ament index.

Run with the venv's Python (``tools/setup_env.sh`` does, once): ``python
tools/build_tf2_msgs.py`` (``--check`` only says whether ``tf2_msgs`` imports).  Needs a C
and C++ compiler and the Python headers; exit status 1 with one sentence when something is
missing, and the node then goes on without ``/tf`` (docs/ros.md, "Frames and TF").
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig
import tempfile

PACKAGE = 'tf2_msgs'
MESSAGE = 'TFMessage'
DEFINITION = 'geometry_msgs/TransformStamped[] transforms\n'
# The message packages TFMessage depends on (directly or through TransformStamped).
DEPENDENCIES = ('geometry_msgs', 'std_msgs', 'builtin_interfaces')
# rmw_fastrtps_cpp serialises with the Fast-CDR type support; rclpy converts through the
# introspection one; rosidl_typesupport_c dispatches between them at run time.
TYPESUPPORTS = ('rosidl_typesupport_c', 'rosidl_typesupport_introspection_c',
                'rosidl_typesupport_fastrtps_c')


class BuildError(RuntimeError):
    """A step that cannot be done here, in one sentence."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--check', action='store_true',
                        help='only say whether tf2_msgs is importable (exit 0) or not (1)')
    parser.add_argument('--keep', metavar='DIR',
                        help='build in DIR and keep the generated sources (default: a '
                             'temporary directory)')
    args = parser.parse_args(argv)
    if args.check:
        return 0 if _importable() else 1
    prefix = pathlib.Path(sys.prefix)
    try:
        if args.keep:
            build(prefix, pathlib.Path(args.keep).absolute())
        else:
            with tempfile.TemporaryDirectory(prefix='tf2_msgs_') as work:
                build(prefix, pathlib.Path(work))
    except BuildError as error:
        print(f'build_tf2_msgs: {error}', file=sys.stderr)
        return 1
    if not _importable():
        print('build_tf2_msgs: built and installed, but `from tf2_msgs.msg import TFMessage` '
              'still fails in a fresh interpreter.', file=sys.stderr)
        return 1
    print(f'build_tf2_msgs: installed {PACKAGE}/msg/{MESSAGE} into {prefix}', file=sys.stderr)
    return 0


def build(prefix: pathlib.Path, work: pathlib.Path) -> None:
    """Generate, compile and install ``tf2_msgs`` into the environment at ``prefix``."""
    for tool in ('gcc', 'g++'):
        if shutil.which(tool) is None:
            raise BuildError(f'{tool} is not installed (apt-get install build-essential).')
    python_include = pathlib.Path(sysconfig.get_paths()['include'])
    if not (python_include / 'Python.h').exists():
        raise BuildError(f'the Python headers are missing ({python_include}/Python.h).')
    share = prefix / 'share'
    for dependency in DEPENDENCIES:
        if not (share / dependency).is_dir():
            raise BuildError(f'{dependency} is not installed in {prefix} (the `ros` extra).')
    os.environ['AMENT_PREFIX_PATH'] = os.pathsep.join(
        filter(None, (str(prefix), os.environ.get('AMENT_PREFIX_PATH'))))

    work.mkdir(parents=True, exist_ok=True)
    source = work / 'src'
    (source / 'msg').mkdir(parents=True, exist_ok=True)
    msg_file = source / 'msg' / f'{MESSAGE}.msg'
    msg_file.write_text(DEFINITION)
    chatter = io.StringIO()     # the generators' progress lines and entry-point warnings
    try:
        with contextlib.redirect_stdout(chatter), contextlib.redirect_stderr(chatter):
            generated = _generate(source, share, work / 'generated')
    except (ImportError, OSError, RuntimeError, ValueError) as error:
        raise BuildError(f'the rosidl generators failed ({type(error).__name__}: {error}).'
                         ) from error
    include = _include_tree(generated, work / 'include')
    libraries = _compile(generated, include, prefix, python_include, work / 'lib')
    _install(prefix, source, generated, include, libraries)


def _generate(source: pathlib.Path, share: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    """Every generated source under ``out/<generator>/`` (the rosidl_cli extensions)."""
    from rosidl_adapter.msg import convert_msg_to_idl
    from rosidl_cli.command.hash.api import generate_type_hashes
    from rosidl_generator_c.cli import GenerateC
    from rosidl_generator_py.cli import GeneratePython
    from rosidl_typesupport_c.cli import GenerateCTypesupport
    from rosidl_typesupport_fastrtps_c.cli import GenerateFastRTPSCTypesupport
    from rosidl_typesupport_introspection_c.cli import GenerateIntrospectionCTypesupport

    convert_msg_to_idl(source, PACKAGE, pathlib.Path('msg', f'{MESSAGE}.msg'), source / 'msg')
    interfaces = [f'{source}:msg/{MESSAGE}.idl']
    hashes = generate_type_hashes(package_name=PACKAGE, interface_files=interfaces,
                                  include_paths=[str(share)], output_path=out / 'hash')
    includes = [str(share)]
    GenerateC('c').generate(PACKAGE, interfaces, includes, out / 'c', hashes)
    GenerateIntrospectionCTypesupport('introspection_c').generate(
        PACKAGE, interfaces, includes, out / 'introspection_c')
    GenerateFastRTPSCTypesupport('fastrtps_c').generate(
        PACKAGE, interfaces, includes, out / 'fastrtps_c')
    GenerateCTypesupport('c', typesupport_implementations=list(TYPESUPPORTS[1:])).generate(
        PACKAGE, interfaces, includes, out / 'typesupport_c')
    GeneratePython('py', typesupport_implementations=list(TYPESUPPORTS)).generate(
        PACKAGE, interfaces, includes, out / 'py')
    return out


def _include_tree(generated: pathlib.Path, include: pathlib.Path) -> pathlib.Path:
    """The generated headers as ``include/tf2_msgs/msg/...``, the way the sources name them."""
    target = include / PACKAGE
    for generator in ('c', 'introspection_c', 'fastrtps_c'):
        for header in (generated / generator).rglob('*.h'):
            destination = target / header.relative_to(generated / generator)
            destination.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(header, destination)
    return include


def _compile(generated: pathlib.Path, include: pathlib.Path, prefix: pathlib.Path,
             python_include: pathlib.Path, out: pathlib.Path) -> dict[str, pathlib.Path]:
    """One shared library per generator; the Python extensions by their import names."""
    import numpy

    out.mkdir(parents=True, exist_ok=True)
    lib = prefix / 'lib'
    packages = sorted(path for path in (prefix / 'include').iterdir() if path.is_dir())
    include_flags = [f'-I{path}' for path in (include, prefix / 'include', *packages)]
    include_flags += [f'-I{python_include}', f'-I{numpy.get_include()}']
    link_flags = [f'-L{lib}', f'-L{out}', f'-Wl,-rpath-link,{lib}', f'-Wl,-rpath-link,{out}']

    def dependency_libraries(suffix: str) -> list[str]:
        return [f'-l{dependency}__{suffix}' for dependency in DEPENDENCIES]

    generator_c = f'lib{PACKAGE}__rosidl_generator_c.so'
    targets = [
        (generator_c, 'gcc', sorted((generated / 'c').rglob('*.c')),
         dependency_libraries('rosidl_generator_c') + ['-lrosidl_runtime_c', '-lrcutils']),
        (f'lib{PACKAGE}__rosidl_typesupport_introspection_c.so', 'gcc',
         sorted((generated / 'introspection_c').rglob('*.c')),
         [f'-l{PACKAGE}__rosidl_generator_c', '-lrosidl_typesupport_introspection_c']
         + dependency_libraries('rosidl_typesupport_introspection_c')
         + dependency_libraries('rosidl_generator_c') + ['-lrosidl_runtime_c', '-lrcutils']),
        (f'lib{PACKAGE}__rosidl_typesupport_fastrtps_c.so', 'g++',
         sorted((generated / 'fastrtps_c').rglob('*.cpp')),
         [f'-l{PACKAGE}__rosidl_generator_c', '-lrosidl_typesupport_fastrtps_c',
          '-lrosidl_typesupport_fastrtps_cpp', '-lfastcdr', '-lrmw']
         + dependency_libraries('rosidl_typesupport_fastrtps_c')
         + dependency_libraries('rosidl_generator_c') + ['-lrosidl_runtime_c', '-lrcutils']),
        (f'lib{PACKAGE}__rosidl_typesupport_c.so', 'g++',
         sorted((generated / 'typesupport_c').rglob('*.cpp')),
         [f'-l{PACKAGE}__rosidl_generator_c', '-lrosidl_typesupport_c']
         + dependency_libraries('rosidl_typesupport_c')
         + dependency_libraries('rosidl_generator_c') + ['-lrosidl_runtime_c', '-lrcutils']),
        (f'lib{PACKAGE}__rosidl_generator_py.so', 'gcc',
         sorted((generated / 'py' / 'msg').glob('*_s.c')),
         [f'-l{PACKAGE}__rosidl_generator_c', f'-l{PACKAGE}__rosidl_typesupport_c']
         + dependency_libraries('rosidl_generator_py')
         + dependency_libraries('rosidl_generator_c') + ['-lrosidl_runtime_c', '-lrcutils']),
    ]
    for typesupport in TYPESUPPORTS:   # the modules rosidl_generator_py imports
        extra = [] if typesupport == 'rosidl_typesupport_c' else [f'-l{typesupport}']
        targets.append((
            f'{PACKAGE}_s__{typesupport}.so', 'gcc',
            [generated / 'py' / f'_{PACKAGE}_s.ep.{typesupport}.c'],
            [f'-l{PACKAGE}__rosidl_generator_py', f'-l{PACKAGE}__{typesupport}',
             f'-l{PACKAGE}__rosidl_generator_c', '-lrosidl_runtime_c', '-lrmw',
             '-lrcutils'] + extra))

    built = {}
    for name, compiler, sources, libraries in targets:
        if not sources:
            raise BuildError(f'the generators wrote no sources for {name}.')
        language = ['-std=c++17'] if compiler == 'g++' else ['-std=c11']
        command = ([compiler, '-shared', '-fPIC', '-O2', *language, *include_flags,
                    *map(str, sources), '-o', str(out / name), *link_flags, *libraries])
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0:
            first = next((line for line in result.stderr.splitlines() if 'error' in line),
                         result.stderr.strip()[:300])
            raise BuildError(f'compiling {name} failed: {first}')
        built[name] = out / name
    return built


def _install(prefix: pathlib.Path, source: pathlib.Path, generated: pathlib.Path,
             include: pathlib.Path, libraries: dict[str, pathlib.Path]) -> None:
    """Copy everything where the ``ros-jazzy-*`` wheels put their packages' files."""
    package = pathlib.Path(sysconfig.get_paths()['purelib']) / PACKAGE
    if package.exists():
        shutil.rmtree(package)
    (package / 'msg').mkdir(parents=True)
    (package / '__init__.py').write_text('')
    for python in (generated / 'py' / 'msg').glob('*.py'):
        shutil.copy2(python, package / 'msg' / python.name)
    for name, path in libraries.items():
        shutil.copy2(path, (prefix / 'lib' / name) if name.startswith('lib') else
                     (package / name))
    share = prefix / 'share' / PACKAGE
    (share / 'msg').mkdir(parents=True, exist_ok=True)
    for suffix in ('msg', 'idl'):
        shutil.copy2(source / 'msg' / f'{MESSAGE}.{suffix}', share / 'msg')
    shutil.copy2(generated / 'hash' / 'msg' / f'{MESSAGE}.json', share / 'msg')
    headers = prefix / 'include' / PACKAGE
    if headers.exists():
        shutil.rmtree(headers)
    shutil.copytree(include, headers)
    index = prefix / 'share' / 'ament_index' / 'resource_index'
    (index / 'packages').mkdir(parents=True, exist_ok=True)
    (index / 'packages' / PACKAGE).write_text('')
    (index / 'rosidl_interfaces').mkdir(parents=True, exist_ok=True)
    (index / 'rosidl_interfaces' / PACKAGE).write_text(
        f'msg/{MESSAGE}.idl\nmsg/{MESSAGE}.msg\n')


def _importable() -> bool:
    """``tf2_msgs/msg/TFMessage`` imports and converts in a fresh interpreter of this venv."""
    probe = ('from tf2_msgs.msg import TFMessage\n'
             'from rclpy.type_support import check_for_type_support\n'
             'check_for_type_support(TFMessage)\n')
    result = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True)
    return result.returncode == 0


if __name__ == '__main__':
    sys.exit(main())

from glob import glob

from setuptools import find_packages, setup

package_name = "pepper_navmap"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="Maps, particle-filter localization and navigation compatible with Nav2's formats and action.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "map_server = pepper_navmap.map_server_node:main",
        "localization = pepper_navmap.localization_node:main",
        "navigator = pepper_navmap.navigator_node:main",
        "navmap_tool = pepper_navmap.navmap_tool:main",
    ]},
)

from setuptools import find_packages, setup

package_name = "pepper_sim"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="The simulated Pepper behind naoqi_bridge's sim backend, and a fake NAOqi for its naoqi backend.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "fake_naoqi = pepper_sim.fake_naoqi:main",
        ],
    },
)

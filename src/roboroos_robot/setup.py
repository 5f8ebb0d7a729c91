from glob import glob

from setuptools import find_packages, setup

package_name = 'roboroos_robot'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='roboroos developers',
    maintainer_email='dev@roboroos.invalid',
    description=('On-board robot software: 25 Hz cognitive loop (occupancy grid, flood fill, '
                 'kicking, path integration) and 1 kHz schema/servo loop (paper section 3).'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'robot_node = roboroos_robot.robot_node:main',
        ],
    },
)

from glob import glob

from setuptools import find_packages, setup

package_name = 'roboroos_common'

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
    description=('Shared field geometry (RoboCup-98 small-size), grid conversions, the robot '
                 'hardware interface and node plumbing used by every roboroos package.'),
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
        ],
    },
)
